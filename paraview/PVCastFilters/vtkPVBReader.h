// A ParaView reader for pvcast's .pvb containers and series: their PV lines and the domain outline, never the dense grid.
#pragma once
#include <memory>
#include <string>

#include "PVCastFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

class vtkMultiProcessController;
class vtkPolyData;

namespace pv {
class PvbFile;
class PvbSeries;
}

// Output 0: the lines `pvcast extract` finds in the container (the arrays of pvcastLinesToPolyData), extracted in
// z-slabs from the bricks of each slab only (extractContainerLines, with the container's recorded strength
// criterion unless MinStrength >= 0), so memory stays at one slab of the container's lattice. Output 1: the outline
// of the domain. Under MPI piece p of n extracts its share of the cell layers, and lines crossing into another
// piece are joined across the ranks (pvcastJoinAcrossRanks): each line whole, on the rank holding its first cell.
// A series index advertises its steps' times (TIME_STEPS), so ParaView's animation plays it; each update extracts
// the step nearest the time asked for, and its lines carry the track_id of `extract --all-times` (LineTracker over
// the step's every line, gathered to each rank, so the ids agree on any number of ranks; computed in step order
// from the first step and kept, so playing forward extracts each step once).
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
    // The strength criterion; < 0: the one the container records.
    vtkSetMacro(MinStrength, double);
    vtkGetMacro(MinStrength, double);
    // "cubic" or "linear": what the points are placed and classified on (pvcast extract --reconstruction).
    vtkSetStdStringFromCharMacro(Reconstruction);
    vtkGetCharFromStdStringMacro(Reconstruction);
    // Cell layers per slab (memory: about 28 bytes per node of a slab's planes).
    vtkSetClampMacro(SlabCells, int, 1, 1 << 20);
    vtkGetMacro(SlabCells, int);

    // Whether the file starts with the .pvb or the series magic (ParaView's reader factory asks).
    int CanReadFile(const char* name);

protected:
    vtkPVBReader();
    ~vtkPVBReader() override;
    int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
    int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
    vtkPVBReader(const vtkPVBReader&) = delete;
    void operator=(const vtkPVBReader&) = delete;
    // The container of the file, or of a series' step.
    const pv::PvbFile& File(std::size_t step);
    // Step k's lines of this piece, tracked from step 0 on (cached in Tracks), into `out`; collective when
    // `controller` is set (the ranks' pieces are joined and gathered for tracking).
    void TrackedLines(std::size_t k, int piece, int pieces, vtkMultiProcessController* controller, vtkPolyData* out);

    std::string FileName;
    double Tolerance = 1e-5;
    double MinSwirl = 0;
    double MinStrength = -1;
    std::string Reconstruction = "cubic";
    int SlabCells = 32;
    std::shared_ptr<const pv::PvbFile> Opened;
    std::shared_ptr<const pv::PvbSeries> Series;
    std::string OpenedName;
    std::size_t OpenedStep = 0;
    struct Tracks;  // the steps' tracked lines so far (ParaView's wrappers never see pvcast's headers)
    std::unique_ptr<Tracks> Tracked;
};
