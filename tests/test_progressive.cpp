// Tests of progressive refinement on the CPU backend: the schedule covers each pixel once, the passes add up to
// the frame byte for byte (dense, container, paged), and the preview fills from the coarse lattice.
#include <catch2/catch.hpp>

#include <set>

#include "core/error.h"
#include "core/fields.h"
#include "core/generators.h"
#include "progressive_checks.h"

using Catch::Contains;

TEST_CASE("the refinement passes hold every pixel exactly once, coarse lattice first", "[progressive]") {
    for (int coarsest : {1, 2, 4, 8, 16}) {
        const auto passes = pv::refinementPasses(coarsest);
        CHECK(passes.size() == std::size_t(1 + 3 * __builtin_ctz(unsigned(coarsest))));
        CHECK(passes.front().stride == coarsest);
        CHECK(passes.front().x == 0);
        CHECK(passes.front().y == 0);
        const int w = 37, h = 23;
        std::vector<int> count(std::size_t(w) * h, 0);
        for (const auto& s : passes)
            for (int y = s.y; y < h; y += s.stride)
                for (int x = s.x; x < w; x += s.stride) ++count[std::size_t(y) * w + x];
        CHECK(std::set<int>(count.begin(), count.end()) == std::set<int>{1});
    }
    CHECK_THROWS_WITH(pv::refinementPasses(3), Contains("must be 1, 2, 4, 8 or 16, not 3"));
    CHECK_THROWS_WITH(pv::checkSubset({4, 4, 0}), Contains("offsets in [0, stride)"));
}

TEST_CASE("cpu: refinement passes add up to the frame, in-core and paged", "[progressive]") {
    pvtest::checkRefinement("cpu");
}

TEST_CASE("cpu: refinement over dense fields, and subsets that miss a tiny frame", "[progressive]") {
    pv::Scene s;
    s.lattice = pv::generate("moving-center", {32, 32, 32}, 0).lattice;
    s.fields = [] {
        return std::make_shared<const pv::FieldSet>(pv::deriveFields(pv::generate("moving-center", {32, 32, 32}, 0), pv::WChoice{}));
    };
    pv::FrameRenderer r(s, pvtest::on("cpu"));
    pv::RenderOptions o = pvtest::oddFrame();
    o.dvr = true;
    pvtest::checkRefinementEqualsFrame(r, o, 8);

    // 5x3 pixels under a stride of 16: most subsets hold no pixel at all, and the passes still add up.
    pv::RenderOptions tiny;
    tiny.width = 5;
    tiny.height = 3;
    pv::ProgressiveFrame pf(16);
    while (!pf.converged()) pf.step(r, tiny);
    pvtest::requireIdenticalFrames(pf.image(), r.render(tiny).image);
}

TEST_CASE("a refinement restarts when the frame changes, and refuses bad options before touching its image", "[progressive]") {
    pvtest::FrameContainer c("moving-center", {24, 24, 24});
    pv::FrameRenderer r(c.scene(), pvtest::on("cpu"));
    pv::ProgressiveFrame pf(4);
    pv::RenderOptions a = pvtest::oddFrame();
    pf.step(r, a);
    pf.step(r, a);
    CHECK(pf.passesDone() == 2);
    pv::RenderOptions b = a;
    b.minSwirl = 0.3;
    pf.step(r, b);
    CHECK(pf.passesDone() == 1);
    CHECK(pf.lastStride() == 4);
    pv::RenderOptions bad = b;
    bad.iterations = 0;
    CHECK_THROWS_WITH(pf.step(r, bad), Contains("--iterations"));
    CHECK(pf.preview().size() == std::size_t(b.width) * b.height * 4);
    while (!pf.converged()) pf.step(r, b);
    pvtest::requireIdenticalFrames(pf.image(), r.render(b).image);
}
