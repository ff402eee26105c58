// The annotation overlay (outline, legend, axes) and the colormap's contrast with the background.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/fields.h"
#include "core/generators.h"
#include "render/annotate.h"
#include "render/frame_renderer.h"
#include "render/progressive.h"

namespace {

pv::Scene stuartScene() {
    pv::Scene s;
    s.lattice = pv::generatorLattice("stuart", {32, 32, 32});
    s.fields = [] {
        return std::make_shared<const pv::FieldSet>(
            pv::deriveFields(pv::generate("stuart", {32, 32, 32}), pv::WChoice::parse("a")));
    };
    return s;
}

pv::RendererOptions cpu() {
    pv::RendererOptions o;
    o.backend = "cpu";
    return o;
}

pv::RenderOptions view() {
    pv::RenderOptions o;
    o.width = 320;
    o.height = 240;
    o.camera.position = pv::Vec3d{-1.5, -9, 4.2};
    o.camera.fovDeg = 32;
    return o;
}

std::size_t differing(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.size(); i += 4) n += a[i] != b[i] || a[i + 1] != b[i + 1] || a[i + 2] != b[i + 2];
    return n;
}

}  // namespace

TEST_CASE("a colormap's part for the lines stands out from the background and is the whole map where it can be", "[annotate]") {
    float lo = 0, hi = 0;
    const pvk::vec3 dark(0.08f, 0.08f, 0.1f), white(1.f, 1.f, 1.f);
    pv::contrastingRange(pvk::PV_CMAP_MAGMA, dark, lo, hi);
    CHECK(lo > 0.1f);
    CHECK(hi == 1.f);
    for (int i = 0; i <= 100; ++i) {
        const pvk::vec3 c = pvk::pv_colormap(pvk::PV_CMAP_MAGMA, lo + (hi - lo) * float(i) / 100.f) - dark;
        CHECK(pvk::length(c) >= pv::kLineContrast * 0.99f);
    }
    pv::contrastingRange(pvk::PV_CMAP_VIRIDIS, white, lo, hi);
    CHECK(lo == 0.f);
    CHECK(hi == 1.f);
    pv::contrastingRange(pvk::PV_CMAP_MAGMA, white, lo, hi);
    CHECK(lo == 0.f);
    CHECK(hi < 1.f);
    // The kernel maps the weakest swirl to the part's low end: magma's zero-swirl lines are not black.
    pv::RenderOptions o = view();
    o.colorBy = pvk::PV_COLOR_SWIRL;
    o.colormap = pvk::PV_CMAP_MAGMA;
    const pv::FieldSet fs = pv::deriveFields(pv::generate("stuart", {16, 16, 16}), pv::WChoice::parse("a"));
    const pvk::pv_render_params p = pv::makeRenderParams(o, fs);
    const pvk::vec3 weakest = pvk::pv_tube_color(p, pvk::PV_CLASS_BIFURCATION, 0.f) - p.background;
    CHECK(pvk::length(weakest) >= pv::kLineContrast * 0.99f);
}

TEST_CASE("annotations change nothing unless asked, and draw the outline, the legend and the axes when asked", "[annotate]") {
    pv::FrameRenderer r(stuartScene(), cpu());
    pv::RenderOptions o = view();
    const pv::Frame plain = r.render(o);
    pv::RenderOptions a = o;
    a.outline = true;
    const pv::Frame outlined = r.render(a);
    // The image under the overlay, and the frame's classes and depths, are the plain frame's.
    CHECK(outlined.image.cls == plain.image.cls);
    CHECK(outlined.image.depth == plain.image.depth);
    const std::size_t outline = differing(plain.image.rgba, outlined.image.rgba);
    // Twelve edges of a box seen from outside: a few hundred pixels at 320 x 240, not the whole image.
    CHECK(outline > 300);
    CHECK(outline < 6000);
    // The projected box corners are drawn, the image's centre is not.
    const pvk::pv_render_params p = pv::makeRenderParams(o, pv::deriveFields(pv::generate("stuart", {32, 32, 32}),
                                                                               pv::WChoice::parse("a")));
    const pvk::vec3 corner = p.box_lo;
    const pvk::vec3 d = corner - p.cam_pos;
    const float z = pvk::dot(d, p.cam_forward);
    const float aspect = float(o.width) / float(o.height);
    const int cx = int((pvk::dot(d, p.cam_right) / (z * p.tan_half_fov * aspect) + 1) * 0.5f * float(o.width));
    const int cy = int((1 - pvk::dot(d, p.cam_up) / (z * p.tan_half_fov)) * 0.5f * float(o.height));
    if (cx >= 0 && cy >= 0 && cx < o.width && cy < o.height && plain.image.depth[std::size_t(cy) * o.width + cx] < 0) {
        const std::size_t i = (std::size_t(cy) * o.width + cx) * 4;
        CHECK((plain.image.rgba[i] != outlined.image.rgba[i] || plain.image.rgba[i + 1] != outlined.image.rgba[i + 1]));
    }
    pv::RenderOptions l = o;
    l.legend = true;
    pv::RenderOptions x = o;
    x.axes = true;
    const std::size_t legend = differing(plain.image.rgba, r.render(l).image.rgba);
    const std::size_t axes = differing(plain.image.rgba, r.render(x).image.rgba);
    CHECK(legend > 100);
    CHECK(axes > 50);
    // The legend sits in the lower right quarter, the axes in the lower left one.
    const pv::Frame legendFrame = r.render(l), axesFrame = r.render(x);
    std::size_t legendOutside = 0, axesOutside = 0;
    for (int y = 0; y < o.height; ++y)
        for (int xx = 0; xx < o.width; ++xx) {
            const std::size_t i = (std::size_t(y) * o.width + xx) * 4;
            const bool changedL = legendFrame.image.rgba[i] != plain.image.rgba[i] || legendFrame.image.rgba[i + 1] != plain.image.rgba[i + 1];
            const bool changedA = axesFrame.image.rgba[i] != plain.image.rgba[i] || axesFrame.image.rgba[i + 1] != plain.image.rgba[i + 1];
            legendOutside += changedL && !(xx >= o.width / 2 && y >= o.height / 2);
            axesOutside += changedA && !(xx < o.width / 2 && y >= o.height / 2);
        }
    CHECK(legendOutside == 0);
    CHECK(axesOutside == 0);
}

TEST_CASE("a refined frame's annotations equal the full frame's, byte for byte", "[annotate]") {
    pv::FrameRenderer r(stuartScene(), cpu());
    pv::RenderOptions o = view();
    o.outline = o.legend = o.axes = true;
    o.colorBy = pvk::PV_COLOR_SWIRL;
    o.dvr = true;
    const pv::Frame full = r.render(o);
    pv::ProgressiveFrame pf(4);
    while (!pf.converged()) {
        pf.step(r, o);
        CHECK(pf.preview().size() == full.image.rgba.size());
    }
    CHECK(pf.image().rgba == full.image.rgba);
    CHECK(pf.preview() == full.image.rgba);
}
