// Explicit PV lines by tensor-product subdivision of the face patches, the paper's baseline, chained into polylines.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/fields.h"
#include "core/grid.h"
#include "core/mask.h"

namespace pv {

// A piece of a larger lattice, for extraction split over ranks or slabs. The field set holds nodes
// [offset, offset + dims) of `whole` (and fScale must be the whole lattice's). Points are placed on `whole` exactly as
// an extraction of the whole lattice places them, and only the links inside cells [ownedLo, ownedHi) of `whole` are
// chained: pieces whose owned boxes partition the cells give disjoint pieces of the whole lattice's lines, split at
// the faces between owned boxes (both pieces end at the same point, bit for bit). Each face (and the point a lone
// vertex is) belongs to the cell above it along its normal, the lattice's top faces to the cell below, and is counted
// by the piece owning that cell. The piece's lines equal the whole lattice's where the field set reaches
// kPartMargin cells beyond the owned box (clipped at the lattice) with exact v and w on those nodes.
struct ExtractPart {
    Lattice whole;
    Dims offset{0, 0, 0};
    Dims ownedLo{0, 0, 0}, ownedHi{0, 0, 0};
};
// Cells a piece's field set must reach beyond its owned box: a root on an owned face is merged with the roots the
// faces sharing its edges found (one cell out), and where it sits on a cell edge, its links are pruned against the
// links of the cells around that edge, whose points need their own neighbours (a second cell).
constexpr int kPartMargin = 2;

// The smallest tolerance the extraction honours: float32's resolution (its epsilon, 1.19e-7). f = v x w is evaluated
// in float32 (the kernel's own sampling), whose rounding (kFloatNoise in extract_face_roots.cpp) puts a floor near
// there under every root's relative residual: below it sub-patch centres reach the tolerance by chance, and roots
// are lost or split at random (Stuart and ABC at 32^3 gain spurious lines at 5e-8) instead of refined.
constexpr double kMinTolerance = 1e-7;

// The reconstructions, as every front end spells them (--reconstruction, the viewer's combo, ParaView's
// Reconstruction): index 1, cubic, is ExtractOptions::cubic and RenderOptions::cubic.
inline constexpr const char* kReconstructions[] = {"linear", "cubic"};
// Whether `name` is the cubic one; throws pv::Error unless it is one of kReconstructions.
bool isCubicReconstruction(const std::string& name);

struct ExtractOptions {
    double tolerance = 1e-5;  // |f| / fScale at a sub-patch centre below which the face point is accepted
    int maxDepth = 30;        // subdivision levels per face before a sub-patch is given up
    std::optional<ExtractPart> part;  // extract one piece of a larger lattice (distributed extraction)
    // Polish every written point on the tricubic Catmull-Rom reconstruction (shaders/pv_cubic.h) and classify it
    // there: the lines the renderer draws by default, and far closer to the exact lines than the trilinear ones.
    // The face roots, their merging and the chaining stay trilinear: the Bernstein filter is exact for those.
    bool cubic = true;
};

// One PV line; per point: class (1 = vortex coreline, complex eigenvalues of J; 0 = bifurcation line),
// swirling strength |Im lambda|, and the relative residual |f| / fScale. Points are in world coordinates.
struct PolyLine {
    std::vector<Vec3d> points;
    std::vector<int> cls;
    std::vector<float> swirl;
    std::vector<float> residual;
    bool closed = false;  // a loop: the last point connects back to the first, which is not repeated
    long long track = -1;  // in a time series: the id shared with the line it continues in the step before (-1: none)
};

struct ExtractResult {
    std::vector<PolyLine> lines;
    std::size_t facesTested = 0;  // all faces of the lattice, each seen by the Bernstein filter once
    std::size_t facesKept = 0;    // faces the filter kept, which were subdivided
    std::size_t facePoints = 0;   // distinct face points after merging duplicates
    std::size_t facesDegenerate = 0;  // kept faces where f vanishes along a curve or an area (a PV surface, e.g.
                                      // v3 = w3 = 0, or v = 0): they contribute no points
    std::vector<std::string> notes;   // what the user should hear (a criterion below the container's), one line each
};

// Throws pv::Error unless `tolerance` is a tolerance the extraction honours: positive, finite, >= kMinTolerance.
void checkTolerance(double tolerance);

// Finds the roots of f = v x w on every face the filter kept, classifies them by J, and connects them
// through the cells into polylines. Lines that end on the domain boundary (or at a lost root) are open.
// Faces on which f vanishes along a whole curve (PV surfaces, not lines) are skipped and counted.
ExtractResult extractLines(const FieldSet& fs, const FaceFlags& faces, const ExtractOptions& options = {});

}  // namespace pv
