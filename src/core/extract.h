// Explicit PV lines by tensor-product subdivision of the face patches, the paper's baseline, chained into polylines.
#pragma once
#include <cstddef>
#include <vector>

#include "core/fields.h"
#include "core/grid.h"
#include "core/mask.h"

namespace pv {

struct ExtractOptions {
    double tolerance = 1e-5;  // |f| / fScale at a sub-patch centre below which the face point is accepted
    int maxDepth = 30;        // subdivision levels per face before a sub-patch is given up
};

// One PV line; per point: class (1 = vortex coreline, complex eigenvalues of J; 0 = bifurcation line),
// swirling strength |Im lambda|, and the relative residual |f| / fScale. Points are in world coordinates.
struct PolyLine {
    std::vector<Vec3d> points;
    std::vector<int> cls;
    std::vector<float> swirl;
    std::vector<float> residual;
    bool closed = false;  // a loop: the last point connects back to the first, which is not repeated
};

struct ExtractResult {
    std::vector<PolyLine> lines;
    std::size_t facesTested = 0;  // all faces of the lattice, each seen by the Bernstein filter once
    std::size_t facesKept = 0;    // faces the filter kept, which were subdivided
    std::size_t facePoints = 0;   // distinct face points after merging duplicates
    std::size_t facesDegenerate = 0;  // kept faces where f vanishes along a curve or an area (a PV surface, e.g.
                                      // v3 = w3 = 0, or v = 0): they contribute no points
};

// Finds the roots of f = v x w on every face the filter kept, classifies them by J, and connects them
// through the cells into polylines. Lines that end on the domain boundary (or at a lost root) are open.
// Faces on which f vanishes along a whole curve (PV surfaces, not lines) are skipped and counted.
ExtractResult extractLines(const FieldSet& fs, const FaceFlags& faces, const ExtractOptions& options = {});

}  // namespace pv
