// PVLines: the parallel-vectors lines of a vector field on image data, distributed over the pipeline's pieces.
#pragma once
#include <string>

#include "PVCastFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

// Extracts the lines `pvcast extract` writes (explicit lines by subdivision, classified by the eigenvalues of J)
// from the input's vector array (SetInputArrayToProcess 0) with w = "a" (acceleration), "b" (jerk) or the name of a
// second point array. Output: polylines with point arrays class, swirling_strength and residual.
//
// Piece p of n owns a z-slab of cells (the translator's Z_SLAB split of the whole extent) and asks upstream for
// kPartMargin + the derivatives' reach (2 for a, 4 for b, 0 for an array) ghost node planes; the residual scale is
// the whole field's (per-plane sums all-reduced over the ranks). The union of the pieces' lines is the serial
// result point for point; a line that crosses from one piece into another is split at the face they share, and
// both pieces end it at the same point, bit for bit.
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
    std::string MaskArray;
    int NanAsSolid = 0;
};
