// PVLines: the parallel-vectors lines of a vector field on image data, distributed over the pipeline's pieces.
#pragma once
#include <string>

#include "PVCastFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

// Extracts the lines `pvcast extract` writes (explicit lines by subdivision, classified by the eigenvalues of J,
// the strength criterion, min swirl: the library's extractFieldLines) from the input's vector point array
// (SetInputArrayToProcess 0) with w = "a" (acceleration), "b" (jerk) or the name of a second point array. Output:
// polylines with the point arrays class, swirling_strength and residual and the cell arrays line_id, closed,
// length and coreline_share. What the CLI refuses (bad options, fewer than 2 nodes on an axis, a spacing float32
// cannot hold, cell-data vectors) fails with its message through ParaView's error output.
//
// Piece p of n owns a z-slab of cells (the translator's Z_SLAB split of the whole extent) and asks upstream for
// kLineMargin + the derivatives' reach (2 for a, 4 for b, 0 for an array) ghost node planes; the residual scale and
// rms|v| are the whole field's (per-plane sums all-reduced over the ranks). Lines crossing from one piece into
// another are joined across the ranks (pvcastJoinAcrossRanks), so the ranks' outputs together are the serial lines
// point for point, each line whole on the rank that owns its first cell, for any number of ranks.
class PVCASTFILTERS_EXPORT vtkPVLinesFilter : public vtkPolyDataAlgorithm {
public:
    static vtkPVLinesFilter* New();
    vtkTypeMacro(vtkPVLinesFilter, vtkPolyDataAlgorithm);
    void PrintSelf(ostream& os, vtkIndent indent) override;

    // "a", "b" or the name of a point array (3 components) on the input's lattice.
    vtkSetStdStringFromCharMacro(W);
    vtkGetCharFromStdStringMacro(W);
    // Relative residual at which subdivision stops (pvcast extract --tolerance).
    vtkSetMacro(Tolerance, double);
    vtkGetMacro(Tolerance, double);
    // Points with a smaller swirling strength are dropped (lines are cut there); 0 keeps all.
    vtkSetMacro(MinSwirl, double);
    vtkGetMacro(MinSwirl, double);
    // The strength criterion (pvcast extract --min-strength): lines are kept only where |J| >= S rms|v| / L.
    vtkSetMacro(MinStrength, double);
    vtkGetMacro(MinStrength, double);

    // Which points hold flow (--mask-array): a point array, nonzero = fluid; empty: the input's vtkGhostType
    // (hidden points) or vtkValidPointMask where it has one. Points that are no fluid are left out (README "Solids").
    vtkSetStdStringFromCharMacro(MaskArray);
    vtkGetCharFromStdStringMacro(MaskArray);
    // 1: NaN and Inf mark points that are no fluid (--nan-as-solid); 0: they refuse the input.
    vtkSetMacro(NanAsSolid, int);
    vtkGetMacro(NanAsSolid, int);

    // Ghost node planes asked of the input for this W.
    int GhostLevels() const;

protected:
    vtkPVLinesFilter();
    ~vtkPVLinesFilter() override = default;
    int FillInputPortInformation(int port, vtkInformation* info) override;
    int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
    int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
    vtkPVLinesFilter(const vtkPVLinesFilter&) = delete;
    void operator=(const vtkPVLinesFilter&) = delete;

    std::string W = "a";
    double Tolerance = 1e-5;
    double MinSwirl = 0;
    double MinStrength = 0.1;  // kDefaultMinStrength, as the CLI's default
    std::string MaskArray;
    int NanAsSolid = 0;
};
