// Figures of extracted lines: per line its length and coreline share, counts by kind, corelines' smoothness.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "core/extract.h"

namespace pv {

// A line is a vortex coreline when most of its points are class 1; a line of one point is an isolated point.
bool isCoreline(const PolyLine& l);

// What one line measures: its length in world units (a loop's closing segment included) and the share of that
// length that is vortex coreline (each segment's halves count for their end points' classes; an isolated point:
// its class). Per-line cell data of the ParaView output and Python's Lines.
struct LineMeasure {
    double length = 0;
    double coreShare = 0;
};
LineMeasure measureLine(const PolyLine& l);

// "N lines (C vortex corelines, B bifurcation lines) and P isolated points": polylines (two or more points) and
// isolated points counted apart, as `pvcast extract` and Python's Lines report them.
std::string lineSummary(const std::vector<PolyLine>& lines);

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
