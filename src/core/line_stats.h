// Smoothness of extracted vortex corelines: how far their points stray from a running local fit, in cells.
#pragma once
#include <cstddef>
#include <vector>

#include "core/extract.h"

namespace pv {

// The roughness of the vortex corelines (lines whose points are mostly class 1) that are at least four windows
// long: the RMS distance, perpendicular to the line and in units of the smallest spacing, of each point from a
// running least-squares quadratic in arc length over a window of `windowVoxels` of the largest spacing (points
// within half a window of an end, or of the lattice's boundary where one-sided differences rule, are left out;
// `lo`/`hi` may narrow the region further). A running mean would count a curved line's curvature as roughness;
// the quadratic follows the bend and leaves what wiggles faster than the window, such as the zig-zag of a vortex
// that jumps from time slice to time slice. 0 for a smooth line.
struct CorelineRoughness {
    double rmsCells = 0;
    std::size_t lines = 0, points = 0;  // the corelines and points it was measured on
};
CorelineRoughness corelineRoughness(const std::vector<PolyLine>& lines, const Lattice& L, double windowVoxels = 8,
                                    Vec3d lo = {-1e300, -1e300, -1e300}, Vec3d hi = {1e300, 1e300, 1e300});

}  // namespace pv
