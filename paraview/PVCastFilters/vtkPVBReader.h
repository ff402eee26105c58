// A ParaView reader for pvcast's .pvb containers and series: their PV lines and the domain outline, never the dense grid.
#pragma once
#include <memory>
#include <string>

#include "PVCastFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

class vtkPolyData;

namespace pv {
class PvbFile;
class PvbSeries;
}

// Output 0: the lines `pvcast extract` finds in the container (class, swirling_strength, residual per point),
// extracted in z-slabs from the bricks of each slab only (extractContainer), so memory stays at one slab of the
// container's lattice. Output 1: the outline of the domain. Piece p of n extracts its share of the cell layers;
// lines crossing into another piece end on the face between them (the same point in both pieces).
// A series index advertises its steps' times (TIME_STEPS), so ParaView's animation plays it; each update extracts
// the step nearest the time asked for, and its lines carry a track_id that follows them from step to step (computed
// in step order from the first and kept, so playing forward extracts each step once; a piece tracks its own lines).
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
    const pv::PvbFile& File(std::size_t step);
    // Step k's lines of this piece, tracked from step 0 on (cached in Tracks), into the output.
    void TrackedLines(std::size_t k, int z0, int z1, vtkPolyData* out);

    std::string FileName;
    double Tolerance = 1e-5;
    double MinSwirl = 0;
    int SlabCells = 32;
    std::shared_ptr<const pv::PvbFile> Opened;
    std::shared_ptr<const pv::PvbSeries> Series;
    std::string OpenedName;
    std::size_t OpenedStep = 0;
    struct Tracks;  // the steps' tracked lines so far (ParaView's wrappers never see pvcast's headers)
    std::unique_ptr<Tracks> Tracked;
};
