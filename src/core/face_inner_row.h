// The Bernstein face test's inner control points for a row of faces at once, in SIMD lanes where the CPU has them.
#pragma once
#include <cstddef>

namespace pv {

// Component k's inner control points (pvk::pv_face_inner: points 1, 3, 4, 5, 7, in out[0..4], each `count` floats)
// of the faces q in [0, count) whose corners c sit at V + 3q + voff[c] in v and W + 3q + woff[c] in w. The kernel's
// own arithmetic, lane by lane: the same floats as one face at a time (no FMA contraction in any variant).
void faceInnerRow(const float* V, const float* W, const std::ptrdiff_t voff[4], const std::ptrdiff_t woff[4], int k,
                  int count, float* const out[5]);

}  // namespace pv
