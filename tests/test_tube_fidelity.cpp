// Rendered tubes against the exact tubes about the closed-form lines: no pixel outside, no hole, close-ups included.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "core/dense_source.h"
#include "core/extract.h"
#include "core/mask.h"
#include "render/cpu_renderer.h"
#include "render/render_options.h"
#include "test_util.h"
#include "tube_fidelity.h"

namespace {

struct Case {
    std::string name;
    int dims;
    std::vector<pvtest::Line> lines;
    pv::CameraSpec camera;  // position and target; the far view when empty
    bool coresOnly = false;
};

pv::FieldSet fields(const std::string& name, int n, const char* w = "a") {
    return pv::deriveFields(pv::generate(name, {n, n, n}), pv::WChoice::parse(w));
}

// Renders the case on the CPU backend over dense fields and measures it against its exact lines, 0.15 voxel band.
pvbench::TubeFidelity measure(const Case& c, bool cubic, int& tubes) {
    pv::FieldSet fs = fields(c.name, c.dims);
    pv::RenderOptions o;
    o.width = 480;
    o.height = 360;
    o.camera = c.camera;
    o.cubic = cubic;
    o.showBifurcations = !c.coresOnly;
    pvk::pv_render_params p = pv::makeRenderParams(o, fs);
    pv::PvMask mask = pv::computeMask(fs, p.radius, p.newton.min_rate);
    pv::DenseSource src(fs, &mask);
    pv::Image img = pv::renderCpu(src, src.grid(), p);
    std::vector<bool> drawn(img.cls.size());
    tubes = 0;
    for (std::size_t i = 0; i < drawn.size(); ++i) tubes += (drawn[i] = img.cls[i] != pvk::PV_CLASS_NONE);
    std::vector<pvbench::RefLine> ref;
    const pv::Lattice& L = fs.v.lattice;
    for (const pvtest::Line& l : c.lines) ref.push_back(pvbench::straightLine(l.p, l.d, L.origin, L.upper()));
    return pvbench::measureTubes(p, drawn, ref, 0.15 * p.voxel);
}

pv::CameraSpec look(pv::Vec3d from, pv::Vec3d at) {
    pv::CameraSpec s;
    s.position = from;
    s.target = at;
    return s;
}

void check(const Case& c, bool cubic) {
    int tubes = 0;
    pvbench::TubeFidelity f = measure(c, cubic, tubes);
    INFO(c.name << (cubic ? " cubic" : " linear") << ": exact tube area " << f.area << " px, drawn " << f.drawn
                << ", outside " << f.outside << ", holes " << f.holes);
    // Not vacuous: the view shows a good part of a tube.
    CHECK(f.area >= 1000);
    CHECK(f.outside <= f.area / 1000);
    CHECK(f.holes <= f.area / 1000);
}

const std::vector<Case>& cases() {
    static const std::vector<Case> list = {
        {"stuart", 128, pvtest::stuartLines(), {}},
        // Close-ups: a core and the saddle line from a few tube radii, along and across the lines.
        {"stuart", 128, pvtest::stuartLines(), look({0.3, -0.45, 1.9}, {2.0, 0.0, 2.0})},
        {"stuart", 128, pvtest::stuartLines(), look({-1.6, 0.5, 1.6}, {2.0 - 3.14159265, 0.0, 2.0})},
        {"moving-center", 64, pvtest::movingCenterLines(), {}},
        {"moving-center", 64, pvtest::movingCenterLines(), look({1.0, -1.2, 1.6}, {0.5, 0.5, 2.0})},
        // The Burgers vortex's coreline through its stagnation point, where v, a and b vanish: one tube, no tuft.
        {"burgers", 64, {{{0, 0, 0}, {0, 0, 1}, 1}}, look({0.5, -0.4, 0.25}, {0, 0, 0}), true},
    };
    return list;
}

}  // namespace

TEST_CASE("tubes follow the exact Stuart lines within 0.15 voxel, far and close up", "[tubes]") {
    for (int i = 0; i < 3; ++i) check(cases()[std::size_t(i)], true);
}

TEST_CASE("tubes follow the exact moving-center line within 0.15 voxel, far and close up", "[tubes]") {
    for (int i = 3; i < 5; ++i) check(cases()[std::size_t(i)], true);
}

TEST_CASE("the Burgers coreline is one tube through its stagnation point", "[tubes]") { check(cases()[5], true); }

TEST_CASE("trilinear tubes follow the exact lines too", "[tubes]") {
    check(cases()[1], false);
    check(cases()[5], false);
}
