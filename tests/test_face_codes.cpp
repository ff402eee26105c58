// The face test through node sign codes and inner control points, face by face and the mask's row by row, gives
// the plain nine-point hull test's verdict.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "core/fields.h"
#include "core/kernel.h"
#include "core/mask.h"

TEST_CASE("the coded face test equals the hull test on all nine control points", "[bernstein]") {
    std::mt19937 rng(11);
    // Small integers make exact zeros and ties common; wide floats cover the general case.
    std::uniform_int_distribution<int> small(-2, 2);
    std::uniform_real_distribution<float> wide(-1.f, 1.f);
    std::size_t differ = 0, vanish = 0;
    for (int t = 0; t < 200000; ++t) {
        pvk::vec3 v[4], w[4];
        for (int c = 0; c < 4; ++c) {
            if (t % 2 == 0) {
                v[c] = pvk::vec3(float(small(rng)), float(small(rng)), float(small(rng)));
                w[c] = pvk::vec3(float(small(rng)), float(small(rng)), float(small(rng)));
            } else {
                v[c] = pvk::vec3(wide(rng), wide(rng), wide(rng));
                w[c] = pvk::vec3(wide(rng), wide(rng), wide(rng));
            }
        }
        bool plain = pvk::pv_face_may_vanish(pvk::pv_face_control_points(v, w));
        differ += plain != pvk::pv_face_may_vanish_vw(v, w);
        vanish += plain;
    }
    CHECK(differ == 0);
    CHECK(vanish > 1000);  // both verdicts occur
}

TEST_CASE("the mask's row-wise face flags equal the face test one face at a time", "[bernstein]") {
    // computeFaceFlags tests each component over whole rows (core/face_inner_row.cpp, SIMD where the CPU has it);
    // every face's flag must still be the kernel's per-face verdict, and 0 where a corner is no fluid. Rows of odd
    // lengths cover the vector loops' tails; small integers make ties and exact zeros common.
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> small(-2, 2);
    std::uniform_real_distribution<float> wide(-1.f, 1.f);
    for (int trial = 0; trial < 4; ++trial) {
        pv::Lattice L;
        L.dims = {19 + 6 * trial, 7 + trial, 6};
        pv::FieldSet fs;
        fs.v = pv::Grid(L, 3);
        fs.w = pv::Grid(L, 3);
        for (std::size_t q = 0; q < fs.v.data.size(); ++q) {
            fs.v.data[q] = trial % 2 ? wide(rng) : float(small(rng));
            fs.w.data[q] = trial % 2 ? wide(rng) : float(small(rng));
        }
        for (std::size_t n = 0; n < L.nodeCount(); n += 37) fs.w.data[3 * n] = std::nanf("");  // solid nodes
        const pv::FaceFlags ff = pv::computeFaceFlags(fs);
        std::size_t differ = 0, vanish = 0;
        for (int a = 0; a < 3; ++a)
            for (int k = 0; k < L.dims[2] - (a == 2 ? 0 : 1); ++k)
                for (int j = 0; j < L.dims[1] - (a == 1 ? 0 : 1); ++j)
                    for (int i = 0; i < L.dims[0] - (a == 0 ? 0 : 1); ++i) {
                        pvk::vec3 v[4], w[4];
                        pv::faceCorners(fs, a, i, j, k, v, w);
                        bool fluid = true;
                        for (int c = 0; c < 4; ++c) fluid = fluid && std::isfinite(w[c].x);
                        const bool want = fluid && pvk::pv_face_may_vanish_vw(v, w);
                        differ += want != ff.mayVanish(a, i, j, k);
                        vanish += want;
                    }
        CHECK(differ == 0);
        CHECK(vanish > 0);
    }
}
