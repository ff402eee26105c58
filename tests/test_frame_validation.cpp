// One validation of frame parameters: the CLI refuses at parse time what would crash or hang later, and messages name
// what the user gave (or say the default is the cause), whichever front end renders.
#include <catch2/catch.hpp>

#include "cli_run.h"
#include "core/error.h"
#include "core/generators.h"
#include "input/params.h"
#include "render/camera.h"
#include "render/render_options.h"

using Catch::Matchers::Contains;
using pvtest::requireCleanFailure;

namespace {

pvk::pv_render_params paramsOf(const pv::RenderOptions& o, double contextMax = 1) {
    pv::Lattice L;
    L.dims = {8, 8, 8};
    L.spacing = {1, 1, 1};
    return pv::makeRenderParams(o, L, {1, 1, contextMax, -1});
}

}  // namespace

TEST_CASE("a bad frame size is a parse error before any window or frame exists", "[params]") {
    pvtest::Scratch s;
    // view --width -1 aborted in a GLFW assertion, --width 0 blamed the display: both now fail on the flag.
    requireCleanFailure(pvtest::pvcast(s, "view stuart --width -1"), "--width: must be an integer from 1 to 16384 pixels, got -1");
    requireCleanFailure(pvtest::pvcast(s, "view stuart --height 0"), "--height: must be an integer from 1 to 16384");
    requireCleanFailure(pvtest::pvcast(s, "render stuart --width 1e9 -o " + (s / "x.png")), "--width");
    requireCleanFailure(pvtest::pvcast(s, "render stuart --context-max nan -o " + (s / "x.png")),
                        "--context-max: must be a number >= 0, got nan");
    requireCleanFailure(pvtest::pvcast(s, "render stuart --min-swirl -inf -o " + (s / "x.png")), "--min-swirl: must be");
}

TEST_CASE("subnormal and huge but finite values are numbers", "[params]") {
    pv::Settings s;
    pv::applyFlagWords(s, {"--min-swirl", "5e-324", "--context-max", "1e300"}, pv::kCmdView);
    CHECK(s.render.minSwirl > 0);
    CHECK(s.render.contextMax == 1e300);
}

TEST_CASE("camera messages blame the flag only when it was given", "[params]") {
    pv::RenderOptions o;
    o.camera.position = pv::Vec3d{3.5, 3.5, 30};  // straight above the target: vertical view, default up 0 0 1
    o.camera.target = pv::Vec3d{3.5, 3.5, 3.5};
    CHECK_THROWS_WITH(paramsOf(o), Contains("the viewing direction is vertical, along the default up vector 0 0 1: "
                                            "give --camera-up"));
    o.camera.up = {0, 0, 2};
    CHECK_THROWS_WITH(paramsOf(o), Contains("--camera-up 0 0 2 is parallel to the viewing direction"));
    o.camera.up = {0, 0, 0};
    CHECK_THROWS_WITH(paramsOf(o), Contains("--camera-up must be a non-zero finite vector, got 0 0 0"));
    // A tiny or huge up vector has a direction like any other.
    o.camera.up = {1e-300, 0, 0};
    CHECK_NOTHROW(paramsOf(o));
    o.camera.up = {1e300, 1e300, 0};
    CHECK_NOTHROW(paramsOf(o));
    o.camera.position = o.camera.target;
    CHECK_THROWS_WITH(paramsOf(o), Contains("the camera position and target coincide"));
}

TEST_CASE("a context maximum float32 cannot hold names --context-max, not a --color-range nobody gave", "[params]") {
    pv::RenderOptions o;
    o.dvr = true;
    o.contextMax = 1e-300;
    CHECK_THROWS_WITH(paramsOf(o), Contains("--context-max must lie within float32's range"));
    o.contextMax = 0;
    CHECK_THROWS_WITH(paramsOf(o, 1e-300), Contains("the default colour range") && Contains("give --color-range"));
    o.colorRange = std::array<double, 2>{0, 1e-300};
    CHECK_THROWS_WITH(paramsOf(o), Contains("--color-range needs two finite numbers LO < HI that differ in float32"));
}
