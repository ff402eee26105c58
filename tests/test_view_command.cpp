// Tests of what the viewer asks of the command line: the render command it prints parses back to the very frame,
// and render flags apply onto a frame (the script's `set`).
#include <catch2/catch.hpp>

#include <sstream>

#include "cli/command_line.h"
#include "core/error.h"
#include "input/input.h"

using Catch::Contains;

namespace {

pv::Command parseWords(const std::string& line) {
    std::istringstream in(line);
    std::vector<std::string> words;
    for (std::string w; in >> w;) words.push_back(w);
    std::vector<const char*> argv;
    for (const std::string& w : words) argv.push_back(w.c_str());
    pv::CommandLine cli;
    return cli.parse(int(argv.size()), argv.data());
}

pv::Command viewCommand() {
    return parseWords("pvcast view stuart --dims 40 32 24 --w b --backend vulkan --device llvmpipe --vram-budget 64 --host-cache 32");
}

// Every frame parameter away from its default, the camera in awkward doubles.
pv::RenderOptions everything() {
    pv::RenderOptions o;
    o.width = 321;
    o.height = 123;
    o.camera.position = pv::Vec3d{0.1 + 0.2, -13.000606188569913, 1e-7};
    o.camera.target = pv::Vec3d{-1.5, 1.0 / 3.0, 2};
    o.camera.up = pv::Vec3d{-0.027370862358715844, 0.23918580921201577, 0.970587958180676};
    o.camera.fovDeg = 27.5;
    o.radius = 0.0625;
    o.background = {0.25, 0.5, 0.75};
    o.minSwirl = 0.3;
    o.iterations = 7;
    o.stepVoxels = 0.7;
    o.skip = pvk::PV_SKIP_MASK;
    o.spheres = true;
    o.dvr = true;
    o.dvrOpacity = 0.125;
    o.dvrColormap = pvk::PV_CMAP_INFERNO;
    o.colorBy = pvk::PV_COLOR_SWIRL;
    o.colormap = pvk::PV_CMAP_CIVIDIS;
    o.colorRange = std::array<double, 2>{0.1, 2.5};
    o.showBifurcations = false;
    return o;
}

}  // namespace

TEST_CASE("the printed render command parses back to the viewer's frame and input", "[cli][view]") {
    const pv::Command c = viewCommand();
    REQUIRE(c.kind == pv::Command::View);
    for (const pv::RenderOptions& o : {pv::RenderOptions{}, everything()}) {
        const std::string line = pv::renderCommandLine(c, o, "out.png");
        INFO(line);
        const pv::Command back = parseWords(line);
        CHECK(back.kind == pv::Command::Render);
        CHECK(back.output == "out.png");
        CHECK(back.in.dims == c.in.dims);
        CHECK(back.in.w == "b");
        CHECK(back.backend == "vulkan");
        CHECK(back.device == "llvmpipe");
        CHECK(back.vramBudgetMiB == 64);
        CHECK(back.hostCacheMiB == 32);
        CHECK(pv::frameOptions(back) == o);
    }
    CHECK(pv::renderCommandLine(c, pv::RenderOptions{}, "a b.png").find("-o 'a b.png'") != std::string::npos);
}

TEST_CASE("render flags apply onto a frame and leave the rest of it", "[cli][view]") {
    const pv::Command c = viewCommand();
    const pv::RenderOptions o = everything();
    const pv::RenderOptions r = pv::applyRenderFlags(c, o, {"--min-swirl", "0.9", "--show", "cores,bifurcations", "--dvr", "off"});
    pv::RenderOptions want = o;
    want.minSwirl = 0.9;
    want.showBifurcations = true;
    want.dvr = false;
    CHECK(r == want);
    // A second camera replaces the first one whole.
    const pv::RenderOptions moved = pv::applyRenderFlags(c, o, {"--camera-position", "1", "2", "3"});
    CHECK(*moved.camera.position == pv::Vec3d{1, 2, 3});
    CHECK(*moved.camera.target == *o.camera.target);
    CHECK_THROWS_WITH(pv::applyRenderFlags(c, o, {"--colormap", "jet"}), Contains("--colormap: must be ramp, viridis, magma, inferno, plasma or cividis, got 'jet'"));
    CHECK_THROWS_WITH(pv::applyRenderFlags(c, o, {"--no-such-flag"}), Contains("--no-such-flag"));
}

TEST_CASE("the viewer's live observer flags change the input and reach the printed command, other input flags do not", "[cli][view]") {
    const pv::Command c = parseWords("pvcast view 'tv-*.nhdr' --series --dt 0.05 --observer optimal --backend cpu");
    pv::InputOptions in = c.in;
    const pv::RenderOptions r = pv::applyRenderFlags(c, c.render, {"--observer-radius", "5", "--min-swirl", "0.2"}, &in);
    CHECK(in.observerRadius == 5);
    CHECK(in.observer == "optimal");
    CHECK(r.minSwirl == 0.2);
    CHECK_THAT(pv::renderCommandLine(c, r, "o.png", &in), Contains("--observer optimal --observer-radius 5"));
    CHECK_THAT(pv::renderCommandLine(c, r, "o.png"), !Contains("--observer-radius"));
    CHECK_THROWS_WITH(pv::applyRenderFlags(c, c.render, {"--observer-radius", "0"}, &in),
                      Contains("--observer-radius: must be an integer from 1 to 64 voxels, got 0"));
    CHECK_THROWS_WITH(pv::applyRenderFlags(c, c.render, {"--dt", "2"}, &in), Contains("--dt is fixed when the view opens"));
}
