// A ParaView reader for pvcast's .pvb containers: their PV lines and the domain outline, never the dense grid.
#pragma once
#include <memory>
#include <string>

#include "PVCastFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

namespace pv {
class PvbFile;
}

// Output 0: the lines `pvcast extract` finds in the container (class, swirling_strength, residual per point),
// extracted in z-slabs from the bricks of each slab only (extractContainer), so memory stays at one slab of the
// container's lattice. Output 1: the outline of the domain. Piece p of n extracts its share of the cell layers;
// lines crossing into another piece end on the face between them (the same point in both pieces).
class PVCASTFILTERS_EXPORT vtkPVBReader : public vtkPolyDataAlgorithm {
public:
    static vtkPVBReader* New();
    vtkTypeMacro(vtkPVBReader, vtkPolyDataAlgorithm);
    void PrintSelf(ostream& os, vtkIndent indent) override;

    vtkSetStdStringFromCharMacro(FileName);
    vtkGetCharFromStdStringMacro(FileName);
    vtkSetMacro(Tolerance, double);
    vtkGetMacro(Tolerance, double);
    vtkSetMacro(MinSwirl, double);
    vtkGetMacro(MinSwirl, double);
    // 1: points placed and classified on the tricubic reconstruction (pvcast extract --reconstruction cubic).
    vtkSetMacro(Cubic, int);
    vtkGetMacro(Cubic, int);
    // Cell layers per slab (memory: about 28 bytes per node of a slab's planes).
    vtkSetClampMacro(SlabCells, int, 1, 1 << 20);
    vtkGetMacro(SlabCells, int);

    // Whether the file starts with the .pvb magic (ParaView's reader factory asks).
    int CanReadFile(const char* name);

protected:
    vtkPVBReader();
    ~vtkPVBReader() override;
    int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
    int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
    vtkPVBReader(const vtkPVBReader&) = delete;
    void operator=(const vtkPVBReader&) = delete;
    const pv::PvbFile& File();

    std::string FileName;
    double Tolerance = 1e-5;
    double MinSwirl = 0;
    int Cubic = 1;
    int SlabCells = 32;
    std::shared_ptr<const pv::PvbFile> Opened;
    std::string OpenedName;
};
