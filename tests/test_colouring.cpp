// Tests of the per-frame colouring and filters in the shared kernel: colour by swirl through a colormap, hidden
// line classes, the context volume's colormap; and their render flags.
#include <catch2/catch.hpp>

#include <cstring>

#include "cli/command_line.h"
#include "core/dense_source.h"
#include "core/error.h"
#include "core/generators.h"
#include "core/mask.h"
#include "render/cpu_renderer.h"
#include "render/render_options.h"

using Catch::Contains;

namespace {

const pv::FieldSet& stuart() {
    static const pv::FieldSet fs = pv::deriveFields(pv::generate("stuart", {48, 48, 48}, 0), pv::WChoice::parse("a"));
    return fs;
}

pv::Image render(const pv::RenderOptions& o) {
    const pv::FieldSet& fs = stuart();
    static const pv::PvMask mask = pv::computeMask(fs, pv::tubeRadius(pv::RenderOptions{}, fs.v.lattice));
    pv::DenseSource src(fs, &mask);
    return pv::renderCpu(src, src.grid(), pv::makeRenderParams(o, fs));
}

pv::RenderOptions frame() {
    pv::RenderOptions o;
    o.width = 160;
    o.height = 120;
    return o;
}

std::size_t count(const pv::Image& img, int cls) {
    std::size_t n = 0;
    for (auto c : img.cls) n += c == cls;
    return n;
}

bool samePixel(const pv::Image& a, const pv::Image& b, std::size_t i) { return std::memcmp(&a.rgba[i * 4], &b.rgba[i * 4], 4) == 0; }

pv::Command parse(std::vector<const char*> args) {
    args.insert(args.begin(), "pvcast");
    pv::CommandLine cli;
    return cli.parse(int(args.size()), args.data());
}

}  // namespace

TEST_CASE("the colormaps are matplotlib's at their knots", "[colour]") {
    // matplotlib 3.6: viridis(0), viridis(1), magma(0.5) (its 129th entry of 256 lies near knot 16 of 32).
    const pvk::vec3 v0 = pvk::pv_colormap(pvk::PV_CMAP_VIRIDIS, 0.0f), v1 = pvk::pv_colormap(pvk::PV_CMAP_VIRIDIS, 1.0f);
    CHECK(v0.x == Approx(0.267004));
    CHECK(v0.y == Approx(0.004874));
    CHECK(v0.z == Approx(0.329415));
    CHECK(v1.x == Approx(0.993248));
    CHECK(v1.y == Approx(0.906157));
    CHECK(v1.z == Approx(0.143936));
    const pvk::vec3 m = pvk::pv_colormap(pvk::PV_CMAP_MAGMA, 0.5f);
    CHECK(m.x == Approx(0.716387).margin(0.004));
    CHECK(m.y == Approx(0.214982).margin(0.004));
    CHECK(m.z == Approx(0.47529).margin(0.004));
    // Out of range clamps to the ends; the ramp is the context volume's blue-to-red.
    const pvk::vec3 below = pvk::pv_colormap(pvk::PV_CMAP_VIRIDIS, -3.0f);
    CHECK((below.x == v0.x && below.y == v0.y && below.z == v0.z));
    const pvk::vec3 r = pvk::pv_colormap(pvk::PV_CMAP_RAMP, 0.0f);
    CHECK((r.x == 0.2f && r.y == 0.35f && r.z == 0.85f));
}

TEST_CASE("hiding a line class removes its tubes and keeps the other's pixels", "[colour]") {
    const pv::Image all = render(frame());
    REQUIRE(count(all, pvk::PV_CLASS_CORE) > 100);
    REQUIRE(count(all, pvk::PV_CLASS_BIFURCATION) > 50);
    pv::RenderOptions o = frame();
    o.showBifurcations = false;
    const pv::Image cores = render(o);
    o.showBifurcations = true;
    o.showCores = false;
    const pv::Image bifs = render(o);
    CHECK(count(cores, pvk::PV_CLASS_BIFURCATION) == 0);
    CHECK(count(bifs, pvk::PV_CLASS_CORE) == 0);
    // Stuart's lines do not overlap in this view: every pixel of a shown class is the same as with both shown.
    std::size_t changed = 0;
    for (std::size_t i = 0; i < all.cls.size(); ++i) {
        const pv::Image& kept = all.cls[i] == pvk::PV_CLASS_CORE ? cores : all.cls[i] == pvk::PV_CLASS_BIFURCATION ? bifs : all;
        changed += kept.cls[i] != all.cls[i] || !samePixel(kept, all, i);
    }
    CHECK(changed == 0);
    o.showCores = o.showBifurcations = false;
    CHECK(count(render(o), pvk::PV_CLASS_NONE) == all.cls.size());
}

TEST_CASE("colour by swirl: the same tubes, coloured by their root's swirling strength", "[colour]") {
    pv::RenderOptions o = frame();
    o.colorBy = pvk::PV_COLOR_SWIRL;
    o.colorRange = std::array<double, 2>{0.0, 1.0};
    const pv::Image bySwirl = render(o);
    // A range above every swirl paints every tube with the colormap's low end: the colour a bifurcation line
    // (swirl 0) gets at range 0 .. 1, while the corelines (swirl about 1) get others.
    o.colorRange = std::array<double, 2>{100.0, 200.0};
    const pv::Image low = render(o);
    const pv::Image byClass = render(frame());
    CHECK(bySwirl.cls == byClass.cls);
    std::size_t bifSame = 0, bif = 0, coreSame = 0, core = 0;
    for (std::size_t i = 0; i < bySwirl.cls.size(); ++i) {
        if (bySwirl.cls[i] == pvk::PV_CLASS_BIFURCATION) bif += 1, bifSame += samePixel(bySwirl, low, i);
        if (bySwirl.cls[i] == pvk::PV_CLASS_CORE) core += 1, coreSame += samePixel(bySwirl, low, i);
    }
    REQUIRE(bif > 50);
    CHECK(bifSame == bif);
    CHECK(coreSame < core / 20);
}

TEST_CASE("the context volume's colormap: ramp is today's transfer function, others recolour it", "[colour]") {
    pv::RenderOptions o = frame();
    o.dvr = true;
    const pv::Image ramp = render(o);
    o.dvrColormap = pvk::PV_CMAP_RAMP;
    CHECK(render(o).rgba == ramp.rgba);
    o.dvrColormap = pvk::PV_CMAP_INFERNO;
    o.dvrOpacity = 0.2;
    const pv::Image inferno = render(o);
    CHECK(inferno.cls == ramp.cls);
    CHECK(inferno.rgba != ramp.rgba);
    o.dvrOpacity = -1;
    CHECK_THROWS_WITH(render(o), Contains("--dvr-opacity"));
    o.dvrOpacity = 0.1;
    o.colorBy = pvk::PV_COLOR_SWIRL;
    o.colorRange = std::array<double, 2>{1.0, 1.0};
    CHECK_THROWS_WITH(render(o), Contains("--color-range needs two finite numbers LO < HI"));
}

TEST_CASE("the colouring flags parse into the render options", "[colour][cli]") {
    const pv::Command d = parse({"render", "stuart", "-o", "x.png"});
    CHECK(d.render == pv::RenderOptions{});
    const pv::Command c = parse({"render", "stuart", "-o", "x.png", "--color-by", "swirl", "--colormap", "cividis", "--color-range",
                                 "0.25", "2", "--show", "bifurcations", "--dvr-colormap", "plasma", "--dvr-opacity", "0.5"});
    CHECK(c.render.colorBy == pvk::PV_COLOR_SWIRL);
    CHECK(c.render.colormap == pvk::PV_CMAP_CIVIDIS);
    CHECK(*c.render.colorRange == std::array<double, 2>{0.25, 2.0});
    CHECK_FALSE(c.render.showCores);
    CHECK(c.render.showBifurcations);
    CHECK(c.render.dvrColormap == pvk::PV_CMAP_PLASMA);
    CHECK(c.render.dvrOpacity == 0.5);
    const pv::Command none = parse({"view", "stuart", "--show", "none"});
    CHECK(none.kind == pv::Command::View);
    CHECK_FALSE((none.render.showCores || none.render.showBifurcations));
    CHECK_THROWS_WITH(parse({"render", "stuart", "-o", "x.png", "--colormap", "jet"}),
                      Contains("--colormap: must be ramp, viridis, magma, inferno, plasma or cividis, got 'jet'"));
    CHECK_THROWS_WITH(parse({"render", "stuart", "-o", "x.png", "--color-by", "speed"}), Contains("must be class or swirl"));
    CHECK_THROWS_WITH(parse({"render", "stuart", "-o", "x.png", "--show", "cores,lines"}), Contains("got 'cores,lines'"));
    CHECK_THROWS_WITH(parse({"render", "stuart", "-o", "x.png", "--color-range", "3", "1"}), Contains("LO < HI"));
    CHECK_THROWS_WITH(parse({"view", "stuart", "--coarse-stride", "3"}), Contains("must be 1, 2, 4, 8 or 16"));
}
