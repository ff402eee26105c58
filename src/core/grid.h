// Dense float32 grids on a regular lattice: the in-memory form of every field pvcast reads or derives.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pv {

using Vec3d = std::array<double, 3>;
using Dims = std::array<int, 3>;

// Where the lattice sits in world space: node (i,j,k) is at origin + (i,j,k) * spacing.
struct Lattice {
    Dims dims{0, 0, 0};
    Vec3d origin{0, 0, 0};
    Vec3d spacing{1, 1, 1};

    std::size_t nodeCount() const { return std::size_t(dims[0]) * dims[1] * dims[2]; }
    std::size_t index(int i, int j, int k) const {
        return (std::size_t(k) * dims[1] + j) * dims[0] + i;
    }
    Vec3d world(double i, double j, double k) const {
        return {origin[0] + i * spacing[0], origin[1] + j * spacing[1], origin[2] + k * spacing[2]};
    }
    Vec3d upper() const { return world(dims[0] - 1, dims[1] - 1, dims[2] - 1); }
    bool sameAs(const Lattice& o) const;
};

// A dense grid of `components` floats per node, interleaved, x fastest.
struct Grid {
    Lattice lattice;
    int components = 3;
    std::vector<float> data;

    Grid() = default;
    Grid(const Lattice& l, int comps) : lattice(l), components(comps), data(l.nodeCount() * comps, 0.f) {}

    float* at(int i, int j, int k) { return data.data() + lattice.index(i, j, k) * components; }
    const float* at(int i, int j, int k) const { return data.data() + lattice.index(i, j, k) * components; }
    const Dims& dims() const { return lattice.dims; }
};

// Throws pv::Error when dims are not positive or would need more than `maxBytes` to hold; 0 means the memory this
// machine has available now (availableMemoryBytes in core/files.h), so a lying header fails before any allocation.
void checkDims(const Dims& dims, int components, std::size_t maxBytes = 0);

// Number of non-finite values (NaN or Inf) in the grid.
std::size_t countNonFinite(const Grid& g);

}  // namespace pv
