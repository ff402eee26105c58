// faceInnerRow: pvk::pv_face_inner over a row of faces, compiled for AVX2 and for the baseline and picked at load time.
#include "core/face_inner_row.h"

#include "core/kernel.h"

namespace pv {

namespace {

// One component, K fixed so the kernel's pv_cross_k loses its branches and the loop vectorizes (the corner
// components are three floats apart: GCC vectorizes such loads with AVX2 shuffles, with SSE2 only in pairs).
template <int K>
__attribute__((always_inline)) inline void innerRow(const float* __restrict V, const float* __restrict W,
                                                     const std::ptrdiff_t voff[4], const std::ptrdiff_t woff[4], int count,
                                                     float* const out[5]) {
    const float *V0 = V + voff[0], *V1 = V + voff[1], *V2 = V + voff[2], *V3 = V + voff[3];
    const float *W0 = W + woff[0], *W1 = W + woff[1], *W2 = W + woff[2], *W3 = W + woff[3];
    float* __restrict c1 = out[0];
    float* __restrict c3 = out[1];
    float* __restrict c4 = out[2];
    float* __restrict c5 = out[3];
    float* __restrict c7 = out[4];
    for (int q = 0; q < count; ++q) {
        const int o = 3 * q;
        pvk::vec3 cv[4] = {pvk::vec3(V0[o], V0[o + 1], V0[o + 2]), pvk::vec3(V1[o], V1[o + 1], V1[o + 2]),
                           pvk::vec3(V2[o], V2[o + 1], V2[o + 2]), pvk::vec3(V3[o], V3[o + 1], V3[o + 2])};
        pvk::vec3 cw[4] = {pvk::vec3(W0[o], W0[o + 1], W0[o + 2]), pvk::vec3(W1[o], W1[o + 1], W1[o + 2]),
                           pvk::vec3(W2[o], W2[o + 1], W2[o + 2]), pvk::vec3(W3[o], W3[o + 1], W3[o + 2])};
        pvk::pv_bez9 p;
        pvk::pv_face_inner(cv, cw, K, p);
        c1[q] = p.c[1];
        c3[q] = p.c[3];
        c4[q] = p.c[4];
        c5[q] = p.c[5];
        c7[q] = p.c[7];
    }
}

}  // namespace

// "avx2" brings no FMA (that is -mfma), so every variant rounds each product and sum as the scalar kernel does.
__attribute__((target_clones("avx2", "default"))) void faceInnerRow(const float* V, const float* W,
                                                                     const std::ptrdiff_t voff[4],
                                                                     const std::ptrdiff_t woff[4], int k, int count,
                                                                     float* const out[5]) {
    if (k == 0)
        innerRow<0>(V, W, voff, woff, count, out);
    else if (k == 1)
        innerRow<1>(V, W, voff, woff, count, out);
    else
        innerRow<2>(V, W, voff, woff, count, out);
}

}  // namespace pv
