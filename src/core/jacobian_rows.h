// The fourth-order Jacobian one node row at a time: the one derivative kernel behind dense and streamed derivation.
#pragma once
#include <cstddef>

#include "core/grid.h"

namespace pv {

// The nodes [lo, hi) that the stencils of nodes [c0, c1) read on an axis of n nodes: 2 either side, but the
// one-sided stencils of the two border nodes reach 4 nodes inward.
inline void stencilReach(int c0, int c1, int n, int& lo, int& hi) {
    lo = c0 - 2;
    hi = c1 + 2;
    if (c0 < 2) hi = hi > 5 ? hi : 5;
    if (c1 > n - 2) lo = lo < n - 5 ? lo : n - 5;
    lo = lo > 0 ? lo : 0;
    hi = hi < n ? hi : n;
}

// A box [lo, lo + size) of a 3-component field held in memory, x fastest, on a lattice of dims `whole`.
// The stencils choose their one-sided forms from whole-lattice indices, so a box with 2 nodes of margin
// (clipped at the lattice) yields exactly the derivatives the whole grid yields.
struct FieldBox {
    const float* data = nullptr;
    Dims lo{0, 0, 0}, size{0, 0, 0}, whole{0, 0, 0};
    const float* at(int i, int j, int k) const {
        return data + ((std::size_t(k - lo[2]) * std::size_t(size[1]) + std::size_t(j - lo[1])) * std::size_t(size[0]) +
                       std::size_t(i - lo[0])) * 3;
    }
    static FieldBox of(const Grid& g) { return {g.data.data(), {0, 0, 0}, g.dims(), g.dims()}; }
};

// J at nodes [i0, i1) of row (j, k), 9 floats per node row-major: M[3c + a] = dv_c/dx_a in world units.
// Fourth-order central differences inside, one-sided fourth-order stencils on and next to the border;
// axes shorter than 5 nodes fall back to second order. The box must hold the stencils' nodes.
void jacobianRow(const FieldBox& v, const Vec3d& spacing, int j, int k, int i0, int i1, float* M);

// The per-node products of a Jacobian M (row-major, as above) that the derived fields are made of.
inline void jacobianTimes(const float* M, const float* x, float* out) {
    for (int c = 0; c < 3; ++c) out[c] = M[c * 3] * x[0] + M[c * 3 + 1] * x[1] + M[c * 3 + 2] * x[2];
}
float vorticityOf(const float* M);  // |curl v|
float swirlOf(const float* M);      // |Im lambda| of J's complex pair, 0 where all eigenvalues are real

}  // namespace pv
