// The face test through node sign codes and inner control points gives the plain nine-point hull test's verdict.
#include <catch2/catch.hpp>

#include <random>

#include "core/kernel.h"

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
