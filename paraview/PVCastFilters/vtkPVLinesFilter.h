// PVLines: the parallel-vectors lines of a vector field on image data, distributed over the pipeline's pieces.
#pragma once
#include <string>

#include <vector>

#include "PVCastFiltersModule.h"
#include "vtkMultiTimeStepAlgorithm.h"

class vtkImageData;
class vtkPolyData;

// Extracts the lines `pvcast extract` writes (explicit lines by subdivision, classified by the eigenvalues of J,
// the strength criterion, min swirl: the library's extractFieldLines) from the input's vector point array
// (SetInputArrayToProcess 0) with w = "a" (acceleration), "b" (jerk), "Da" (the material acceleration dv/dt + Jv
// of time-varying input) or the name of a second point array. Output: polylines with the point arrays class,
// swirling_strength and residual and the cell arrays line_id, closed, length and coreline_share. What the CLI
// refuses (bad options, fewer than 2 nodes on an axis, a spacing float32 cannot hold, cell-data vectors) fails
// with its message through ParaView's error output.
//
// For W = "Da" it asks the pipeline for the time step shown and its neighbours (the second-order stencil of
// pv::timeDerivativeStencil over the input's TIME_STEPS: central, one-sided at the ends), the way temporal filters
// do (vtkMultiTimeStepAlgorithm), and derives dv/dt from them on each piece's own extent.
//
// Piece p of n owns a z-slab of cells (the translator's Z_SLAB split of the whole extent) and asks upstream for
// kLineMargin + the derivatives' reach (2 for a and Da, 4 for b, 0 for an array) ghost node planes; the residual
// scale and rms|v| are the whole field's (per-plane sums all-reduced over the ranks). Lines crossing from one piece
// into another are joined across the ranks (pvcastJoinAcrossRanks), so the ranks' outputs together are the serial
// lines point for point, each line whole on the rank that owns its first cell, for any number of ranks.
class PVCASTFILTERS_EXPORT vtkPVLinesFilter : public vtkMultiTimeStepAlgorithm {
public:
    static vtkPVLinesFilter* New();
    vtkTypeMacro(vtkPVLinesFilter, vtkMultiTimeStepAlgorithm);
    void PrintSelf(ostream& os, vtkIndent indent) override;

    // "a", "b", "Da", "liutex" (the Liutex core lines: R takes v's place, w = grad |R|) or the name of a point array
    // (3 components) on the input's lattice.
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
    // "cubic" or "linear": what the points are placed and classified on (pvcast extract --reconstruction).
    vtkSetStdStringFromCharMacro(Reconstruction);
    vtkGetCharFromStdStringMacro(Reconstruction);

    // Which points hold flow (--mask-array): a point array, nonzero = fluid; empty: the input's vtkGhostType
    // (hidden points) or vtkValidPointMask where it has one. Points that are no fluid are left out (README "Solids").
    vtkSetStdStringFromCharMacro(MaskArray);
    vtkGetCharFromStdStringMacro(MaskArray);
    // 1: NaN and Inf mark points that are no fluid (--nan-as-solid); 0: they refuse the input.
    vtkSetMacro(NanAsSolid, int);
    vtkGetMacro(NanAsSolid, int);

    // "none" or "optimal" (pvcast --observer): the cores the optimal local observer sees, from v and dv/dt of
    // time-varying input (the neighbouring steps are requested as for Da); W must be a or Da.
    vtkSetStdStringFromCharMacro(Observer);
    vtkGetCharFromStdStringMacro(Observer);
    // Its neighbourhood, a cube of 2R + 1 points a side (pvcast --observer-radius).
    vtkSetMacro(ObserverRadius, int);
    vtkGetMacro(ObserverRadius, int);

    // Ghost node planes asked of the input for this W.
    int GhostLevels() const;

protected:
    vtkPVLinesFilter();
    ~vtkPVLinesFilter() override = default;
    int FillInputPortInformation(int port, vtkInformation* info) override;
    int FillOutputPortInformation(int port, vtkInformation* info) override;
    int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
    // The piece, ghost planes and Z-slab split asked of the input, again for each time step of a W = Da request:
    // the executive resets them to its defaults before each.
    vtkTypeBool ProcessRequest(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
    int Execute(vtkInformation*, const std::vector<vtkSmartPointer<vtkDataObject>>& inputs,
                vtkInformationVector* out) override;

private:
    vtkPVLinesFilter(const vtkPVLinesFilter&) = delete;
    void RequestPiece(vtkInformation* inInfo, vtkInformation* outInfo) const;
    // W = Da and the observer read dv/dt from the neighbouring time steps.
    bool NeedsTimeDerivative() const;
    void operator=(const vtkPVLinesFilter&) = delete;

    // The lines of `img` (the time shown); for W = Da, dv/dt is the sum of weights[i] times the vectors of steps[i].
    int Extract(vtkImageData* img, const std::vector<vtkImageData*>& steps, const std::vector<double>& weights,
                vtkInformation* outInfo, vtkPolyData* output);

    std::string W = "a";
    std::vector<double> StencilWeights;  // W = Da: of the requested times after the first (the time shown)
    double Tolerance = 1e-5;
    double MinSwirl = 0;
    double MinStrength = 0.1;  // kDefaultMinStrength, as the CLI's default
    std::string Reconstruction = "cubic";
    std::string MaskArray;
    int NanAsSolid = 0;
    std::string Observer = "none";
    int ObserverRadius = 2;  // the CLI's default
};
