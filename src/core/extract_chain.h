// Chaining of the explicit extraction: merged face points linked through the cells into polylines.
#pragma once
#include <array>
#include <cstddef>
#include <functional>
#include <utility>
#include <vector>

#include "core/extract.h"
#include "core/kernel.h"

namespace pv {
namespace extract {

// A merged face point with everything the chaining and the output need.
struct FacePoint {
    std::array<double, 3> p;   // voxel coordinates of the root found on the face's patch, which the chaining reads
    std::array<double, 3> at;  // where the point is written: p, or p polished on the tricubic reconstruction
    pvk::vec3 tangent;         // unit, voxel coordinates; zero where the line direction is undefined
    int cls;
    float swirl, residual;
};

struct Link {
    int a, b;
    double score;
    std::size_t cell;  // the cell the segment runs through
};

// Pairs the points in each cell (cellOf: (cell index, point) pairs, sorted and deduplicated here): two are
// joined; more are matched greedily by how well each segment continues the line.
std::vector<Link> linkCells(const std::vector<FacePoint>& pts, std::vector<std::pair<std::size_t, int>>& cellOf);

// Walks the link graph (degree <= 2) into polylines: open chains from their ends first, then the loops. Only links
// in cells `ownsCell` accepts are walked (all, outside a part), after pruning, which weighs every link; a point left
// without any link is a line of its own where `ownsPoint` says so.
std::vector<PolyLine> walk(const std::vector<FacePoint>& pts, std::vector<Link> links, const Lattice& L,
                           const std::function<bool(std::size_t)>& ownsCell, const std::vector<char>& ownsPoint);

}  // namespace extract
}  // namespace pv
