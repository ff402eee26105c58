// Tests of the CPU ray caster against the exact Stuart lines: where tubes appear, their classes and the filter.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/dense_source.h"
#include "core/error.h"
#include "render/cpu_renderer.h"
#include "render/render_options.h"
#include "test_util.h"

namespace {

struct Frame {
    pv::Image img;
    pvk::pv_render_params p;
    pv::RenderStats stats;
};

const pv::FieldSet& stuart() {
    static const pv::FieldSet fs = pv::deriveFields(pv::generate("stuart"), pv::WChoice::parse("a"));
    return fs;
}

Frame render(const pv::FieldSet& fs, pv::RenderOptions o) {
    Frame f;
    f.p = pv::makeRenderParams(o, fs);
    pv::PvMask mask = pv::computeMask(fs, pv::tubeRadius(o, fs.v.lattice));
    pv::DenseSource src(fs, &mask);
    f.img = pv::renderCpu(src, src.grid(), f.p, &f.stats);
    return f;
}

pv::RenderOptions small() {
    pv::RenderOptions o;
    o.width = 256;
    o.height = 192;
    o.radius = 0.12;  // about 1.7 voxels in x: thick enough to count pixels at this size
    return o;
}

pv::Vec3d hitPoint(const Frame& f, int x, int y) {
    pvk::vec3 d = pvk::pv_camera_ray(f.p, x, y);
    float t = f.img.depth[std::size_t(y) * f.img.width + x];
    pvk::vec3 h = f.p.cam_pos + d * t;
    return {h.x, h.y, h.z};
}

// World distance from x to an exact line.
double worldDistance(const pv::Vec3d& x, const pvtest::Line& l) {
    pv::Lattice unit;
    return pvtest::voxelDistance(unit, x, l);
}

// The pixel that world point x projects to, or false when it is behind the camera or off the image.
bool project(const Frame& f, const pv::Vec3d& x, int& px, int& py) {
    pvk::vec3 v = pvk::vec3(float(x[0]), float(x[1]), float(x[2])) - f.p.cam_pos;
    float z = pvk::dot(v, f.p.cam_forward);
    if (z <= 0) return false;
    float aspect = float(f.p.width) / float(f.p.height);
    float sx = pvk::dot(v, f.p.cam_right) / z / (aspect * f.p.tan_half_fov);
    float sy = pvk::dot(v, f.p.cam_up) / z / f.p.tan_half_fov;
    px = int(std::floor((sx + 1) / 2 * f.p.width));
    py = int(std::floor((1 - sy) / 2 * f.p.height));
    return px >= 0 && py >= 0 && px < f.p.width && py < f.p.height;
}

int tubePixels(const pv::Image& img) {
    int n = 0;
    for (auto c : img.cls) n += c != pvk::PV_CLASS_NONE;
    return n;
}

}  // namespace

TEST_CASE("every tube pixel lies on a tube about an exact Stuart line, with its class", "[render]") {
    Frame f = render(stuart(), small());
    auto lines = pvtest::stuartLines();
    double r = f.p.radius;
    int tubes = 0;
    for (int y = 0; y < f.img.height; ++y)
        for (int x = 0; x < f.img.width; ++x) {
            int cls = f.img.cls[std::size_t(y) * f.img.width + x];
            if (cls == pvk::PV_CLASS_NONE) continue;
            ++tubes;
            pv::Vec3d h = hitPoint(f, x, y);
            double best = 1e30;
            int which = 0;
            for (std::size_t i = 0; i < lines.size(); ++i) {
                double d = worldDistance(h, lines[i]);
                if (d < best) { best = d; which = int(i); }
            }
            // The hit sits on the tube surface: radius from the line, up to the tube's straight-cylinder error.
            REQUIRE(best == Approx(r).margin(0.02 * r));
            REQUIRE(cls == (lines[which].cls == 1 ? pvk::PV_CLASS_CORE : pvk::PV_CLASS_BIFURCATION));
        }
    CHECK(tubes > 500);
}

TEST_CASE("the exact Stuart lines project onto tube pixels of their class", "[render]") {
    Frame f = render(stuart(), small());
    int seen = 0, total = 0;
    for (const auto& l : pvtest::stuartLines())
        for (int n = 1; n < 100; ++n) {
            // Stay half a tube radius away from the domain ends, where the tubes are clipped.
            double t = 1.05 + 1.9 * n / 100.0;
            pv::Vec3d x{l.p[0] + t, 0, t};
            int px, py;
            if (!project(f, x, px, py)) continue;
            ++total;
            int cls = f.img.cls[std::size_t(py) * f.img.width + px];
            seen += cls == (l.cls == 1 ? pvk::PV_CLASS_CORE : pvk::PV_CLASS_BIFURCATION);
        }
    CHECK(total > 250);
    CHECK(seen >= int(0.98 * total));
}

TEST_CASE("filter on and off give the same image up to the face assumption", "[render]") {
    pv::RenderOptions on = small(), off = small();
    off.skip = pvk::PV_SKIP_NONE;
    Frame a = render(stuart(), on), b = render(stuart(), off);
    int tubes = std::max(tubePixels(a.img), tubePixels(b.img));
    int classDiff = 0, colourDiff = 0;
    for (std::size_t i = 0; i < a.img.cls.size(); ++i) {
        classDiff += a.img.cls[i] != b.img.cls[i];
        int d = 0;
        for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a.img.rgba[i * 4 + c]) - int(b.img.rgba[i * 4 + c])));
        colourDiff += d > 8;
    }
    INFO("tube pixels " << tubes << ", class differs " << classDiff << ", colour differs " << colourDiff);
    CHECK(tubes > 500);
    // Only silhouette pixels at the clipped line ends may differ.
    CHECK(classDiff <= tubes / 100);
    CHECK(colourDiff <= tubes / 50);
    // The filter does skip work.
    CHECK(a.stats.seeds * 20 < b.stats.seeds);
}

TEST_CASE("spheres land on the lines too", "[render]") {
    pv::RenderOptions o = small();
    o.spheres = true;
    Frame f = render(stuart(), o);
    auto lines = pvtest::stuartLines();
    int tubes = 0;
    for (int y = 0; y < f.img.height; ++y)
        for (int x = 0; x < f.img.width; ++x) {
            if (f.img.cls[std::size_t(y) * f.img.width + x] == pvk::PV_CLASS_NONE) continue;
            ++tubes;
            pv::Vec3d h = hitPoint(f, x, y);
            double best = 1e30;
            for (const auto& l : lines) best = std::min(best, worldDistance(h, l));
            REQUIRE(best <= f.p.radius * 1.02);
        }
    CHECK(tubes > 300);
}

TEST_CASE("the swirl filter removes bifurcation lines and keeps cores", "[render]") {
    pv::RenderOptions o = small();
    o.minSwirl = 0.1;
    Frame f = render(stuart(), o);
    int core = 0, bif = 0;
    for (auto c : f.img.cls) {
        core += c == pvk::PV_CLASS_CORE;
        bif += c == pvk::PV_CLASS_BIFURCATION;
    }
    CHECK(core > 300);
    CHECK(bif == 0);
}

TEST_CASE("context volume rendering keeps tube classes and depths", "[render]") {
    pv::RenderOptions o = small();
    Frame plain = render(stuart(), o);
    o.dvr = true;
    Frame dvr = render(stuart(), o);
    CHECK(plain.img.cls == dvr.img.cls);
    int tinted = 0;
    for (std::size_t i = 0; i < plain.img.cls.size(); ++i)
        if (plain.img.cls[i] == pvk::PV_CLASS_NONE)
            tinted += plain.img.rgba[i * 4 + 0] != dvr.img.rgba[i * 4 + 0];
    CHECK(tinted > 1000);
}

TEST_CASE("render options are validated", "[render]") {
    pv::RenderOptions o = small();
    o.iterations = 0;
    CHECK_THROWS_WITH(pv::makeRenderParams(o, stuart()), Catch::Contains("--iterations must be between 1 and 100"));
    o = small();
    o.background = {2, 0, 0};
    CHECK_THROWS_WITH(pv::makeRenderParams(o, stuart()), Catch::Contains("--background components must lie in [0, 1]"));
    o = small();
    o.camera.position = pv::Vec3d{0, 0, 2};
    o.camera.target = pv::Vec3d{0, 0, 2};
    CHECK_THROWS_WITH(pv::makeRenderParams(o, stuart()), Catch::Contains("camera position and target coincide"));
}

TEST_CASE("hdda skipping gives exactly the mask image with fewer samples", "[render]") {
    pv::RenderOptions m = small(), h = small();
    m.skip = pvk::PV_SKIP_MASK;
    h.skip = pvk::PV_SKIP_HDDA;
    for (bool dvr : {false, true}) {
        m.dvr = h.dvr = dvr;
        Frame a = render(stuart(), m), b = render(stuart(), h);
        CHECK(a.img.rgba == b.img.rgba);
        CHECK(a.img.cls == b.img.cls);
        CHECK(a.stats.seeds == b.stats.seeds);
        CHECK(b.stats.samples * 3 < a.stats.samples);
    }
}
