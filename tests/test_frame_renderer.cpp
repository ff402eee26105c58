// Tests of the frame API on the CPU backend: what stays resident between frames, and what a frame may ask for.
#include <catch2/catch.hpp>

#include "core/cancel.h"
#include "core/error.h"
#include "core/fields.h"
#include "core/generators.h"
#include "frame_checks.h"
#include "input/scene.h"

namespace {

using Catch::Contains;
using pvtest::FrameContainer;

}  // namespace

TEST_CASE("cpu: a second frame over a resident container reads and decodes nothing", "[frame]") {
    pvtest::checkResidentSecondFrame("cpu");
}

TEST_CASE("cpu: a paged second frame loads only the bricks the first did not leave resident", "[frame]") {
    pvtest::checkPagedSecondFrame("cpu");
}

namespace {

// Dense Stuart 36^3 whose fields count their loads, and CPU options whose log counts the masks made: what the
// frame API computes for dense input, observed from outside.
pv::Scene countingStuart(int& loads) {
    pv::Scene s;
    s.lattice = pv::generate("stuart", {36, 36, 36}, 0).lattice;
    s.fields = [&loads] {
        ++loads;
        return std::make_shared<const pv::FieldSet>(pv::deriveFields(pv::generate("stuart", {36, 36, 36}, 0), pv::WChoice{}));
    };
    return s;
}

pv::RendererOptions countingMasks(int& masks) {
    pv::RendererOptions opt = pvtest::on("cpu");
    opt.log = [&masks](const std::string& line) { masks += line.rfind("mask: ", 0) == 0; };
    return opt;
}

}  // namespace

TEST_CASE("cpu: dense fields load once, and the mask is recomputed only for a wider radius", "[frame]") {
    int loads = 0, masks = 0;
    const pv::Scene s = countingStuart(loads);
    const pv::RendererOptions opt = countingMasks(masks);
    pv::FrameRenderer r(s, opt);
    CHECK(loads == 0);
    const double r0 = r.defaultRadius();
    CHECK(std::isinf(r.maxRadius()));

    pv::Frame f1 = r.render(pvtest::firstFrame());
    pv::RenderOptions narrow = pvtest::secondFrame(r.lattice(), r0);  // 0.6 of the default radius
    pv::Frame f2 = r.render(narrow);
    CHECK(loads == 1);
    CHECK(masks == 1);
    pv::RenderOptions wide = narrow;
    wide.radius = 1.8 * r0;
    pv::Frame f3 = r.render(wide);
    CHECK(loads == 1);
    CHECK(masks == 2);

    // Each equals a renderer that saw only that frame (its mask dilated by exactly that frame's radius).
    for (const auto* o : {&narrow, &wide}) {
        pv::FrameRenderer fresh(s, pvtest::on("cpu"));
        pvtest::requireSameFrame((o == &narrow ? f2 : f3).image, fresh.render(*o).image);
    }
    REQUIRE(pvtest::linePixels(f3.image) > pvtest::linePixels(f2.image));
}

TEST_CASE("a frame may not ask for tubes wider than the container's mask dilation", "[frame]") {
    FrameContainer c("moving-center", {24, 24, 24});
    pv::FrameRenderer r(c.scene(), pvtest::on("cpu"));
    CHECK(r.maxRadius() == c.file->info().radius);
    pv::RenderOptions o = pvtest::firstFrame();
    o.radius = 2 * r.maxRadius();
    CHECK_THROWS_WITH(r.render(o), Contains("exceeds the") && Contains("the container's mask was dilated by") &&
                                       Contains("convert again with --radius"));
    o.radius = r.maxRadius();
    CHECK(pvtest::linePixels(r.render(o).image) > 0);
}

TEST_CASE("renderer options are checked when the renderer is built", "[frame]") {
    FrameContainer c("moving-center", {16, 16, 16});
    pv::RendererOptions o = pvtest::on("gpu");
    CHECK_THROWS_WITH(pv::FrameRenderer(c.scene(), o), Contains("--backend must be vulkan, cpu or auto"));
    o = pvtest::on("cpu", std::nan(""));
    CHECK_THROWS_WITH(pv::FrameRenderer(c.scene(), o), Contains("--vram-budget must be"));
    o = pvtest::on("cpu");
    o.hostCacheMiB = -1;
    CHECK_THROWS_WITH(pv::FrameRenderer(c.scene(), o), Contains("--host-cache must be"));
}

TEST_CASE("openScene opens the input at once and loads nothing large", "[frame]") {
    pv::InputOptions in;
    in.input = "tornado";
    in.dims = {20, 22, 24};
    pv::Scene s = pv::openScene(in, false, false);
    CHECK(s.lattice.dims == pv::Dims{20, 22, 24});
    CHECK_FALSE(s.container);
    REQUIRE(s.fields);
    REQUIRE(s.convert);
    in.input = "/nonexistent/flow.nhdr";
    CHECK_THROWS_AS(pv::openScene(in, false, false), pv::Error);
}

TEST_CASE("prepare makes a frame's fields and mask resident, and a cancel scope stops it", "[frame]") {
    int loads = 0, masks = 0;
    const pv::Scene s = countingStuart(loads);
    const pv::RendererOptions opt = countingMasks(masks);
    const pv::RenderOptions o = pvtest::firstFrame();
    {
        // A superseded recompute (the viewer's next radius): the scope says stop, the mask is never made.
        pv::FrameRenderer r(s, opt);
        pv::CancelScope stop([] { return true; });
        CHECK_THROWS_AS(r.prepare(o), pv::Cancelled);
        CHECK(masks == 0);
    }
    loads = 0;
    pv::FrameRenderer r(s, opt);
    r.prepare(o);
    CHECK(loads == 1);
    CHECK(masks == 1);
    // The frame then loads and masks nothing more, and is the frame of a renderer that was not prepared.
    const pv::Frame f = r.render(o);
    CHECK(loads == 1);
    CHECK(masks == 1);
    pv::FrameRenderer fresh(s, pvtest::on("cpu"));
    pvtest::requireSameFrame(f.image, fresh.render(o).image);
    // A time asked of a single field is refused as render refuses it.
    pv::RenderOptions timed = o;
    timed.time = 1.0;
    CHECK_THROWS_WITH(r.prepare(timed), Contains("this input is a single field"));
}
