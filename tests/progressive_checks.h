// Checks of progressive refinement shared by the CPU test binary and the Vulkan one: the passes add up to render().
#pragma once
#include <catch2/catch.hpp>

#include <cstring>

#include "frame_checks.h"
#include "render/progressive.h"

namespace pvtest {

// Every byte of two frames, depth included (as bits: -1 where no tube, the hit's ray parameter elsewhere).
inline void requireIdenticalFrames(const pv::Image& a, const pv::Image& b) {
    requireSameFrame(a, b);
    REQUIRE(a.depth.size() == b.depth.size());
    CHECK(std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * sizeof(float)) == 0);
}

// Refines frame `o` pass by pass and requires the converged image to equal render()'s byte for byte, the work
// counters to add up to the full frame's (paged: plus the coarse pass's), and the first pass's preview to be the
// coarse lattice upscaled.
inline void checkRefinementEqualsFrame(pv::FrameRenderer& r, const pv::RenderOptions& o, int coarsest) {
    const pv::Frame full = r.render(o);
    pv::ProgressiveFrame pf(coarsest);
    int steps = 0;
    pv::RenderStats coarseWork;
    while (!pf.converged()) {
        pf.step(r, o);
        if (++steps == 1) coarseWork = pf.work();
        if (steps == 1 && coarsest > 1) {
            CHECK(pf.lastStride() == coarsest);
            // Pixel (x, y) shows the coarse pixel at the top-left corner of its block, which is already exact.
            const std::vector<std::uint8_t>& shown = pf.preview();
            std::size_t wrong = 0;
            for (int y = 0; y < o.height; ++y)
                for (int x = 0; x < o.width; ++x) {
                    const std::size_t at = std::size_t(y) * o.width + x;
                    const std::size_t corner = std::size_t(y - y % coarsest) * o.width + std::size_t(x - x % coarsest);
                    wrong += std::memcmp(&shown[at * 4], &full.image.rgba[corner * 4], 4) != 0;
                }
            CHECK(wrong == 0);
        }
        REQUIRE(steps <= pf.passes());
    }
    CHECK(steps == pf.passes());
    INFO("coarsest stride " << coarsest << ", " << o.width << "x" << o.height);
    requireIdenticalFrames(pf.image(), full.image);
    CHECK(pf.preview() == full.image.rgba);
    if (!full.stats.paging.paged || coarsest == 1) {
        CHECK(pf.work().samples == full.stats.work.samples);
        CHECK(pf.work().seeds == full.stats.work.seeds);
        CHECK(pf.work().hits == full.stats.work.hits);
    } else {
        // Paged: the coarse pass, then the whole frame in one pass (its bricks read once), whose rays include the
        // coarse pass's again: the work is the full frame's plus the coarse pass's, exactly.
        CHECK(pf.passes() == 2);
        CHECK(pf.work().samples == full.stats.work.samples + coarseWork.samples);
        CHECK(pf.work().seeds == full.stats.work.seeds + coarseWork.seeds);
        CHECK(pf.work().hits == full.stats.work.hits + coarseWork.hits);
        CHECK(coarseWork.samples > 0);
        CHECK(coarseWork.samples * 4 < full.stats.work.samples);
    }
    REQUIRE(linePixels(full.image) > 50);
}

// The same frame as two checks above need it: odd sizes, so the lattices do not tile the frame evenly.
inline pv::RenderOptions oddFrame() {
    pv::RenderOptions o;
    o.width = 101;
    o.height = 67;
    return o;
}

// In-core and paged containers, dense input, every coarsest stride, and a frame with every parameter changed.
inline void checkRefinement(const std::string& backend) {
    FrameContainer c("stuart", {40, 40, 40});
    pv::FrameRenderer inCore(c.scene(), on(backend));
    for (int coarsest : {1, 2, 4, 8}) checkRefinementEqualsFrame(inCore, oddFrame(), coarsest);
    pv::RenderOptions changed = secondFrame(c.file->info().lattice, c.file->info().radius);
    changed.colorBy = pvk::PV_COLOR_SWIRL;
    changed.colormap = pvk::PV_CMAP_MAGMA;
    checkRefinementEqualsFrame(inCore, changed, 4);
    CHECK(inCore.validationMessages().empty());

    // A pool one brick short of the container: every pass pages.
    const pv::RenderOptions o = oddFrame();
    const std::size_t leaves = c.file->leafCount();
    const double budget = double(pv::frameOverheadBytes(leaves, c.file->header().maskSize, o.width, o.height) +
                                 (leaves - 1) * (pv::kBrickFloats * sizeof(float) + 4)) / double(1 << 20);
    pv::FrameRenderer paged(c.scene(), on(backend, budget));
    REQUIRE(paged.render(o).stats.paging.paged);
    checkRefinementEqualsFrame(paged, o, 4);
    CHECK(paged.validationMessages().empty());
}

}  // namespace pvtest
