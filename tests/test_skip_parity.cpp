// Tests that --skip none, mask and hdda agree: the kernel's acceptance rules that make the filter exact, and the images.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/dense_source.h"
#include "core/generators.h"
#include "core/mask.h"
#include "render/cpu_renderer.h"
#include "render/render_options.h"

namespace {

pv::FieldSet field(const std::string& name, int n) {
    return pv::deriveFields(pv::generate(name, {n, n, n}), pv::WChoice::parse("a"));
}

pvk::ivec3 cellOf(const pvk::pv_grid& g, pvk::vec3 x) {
    pvk::ivec3 c;
    pvk::vec3 t;
    pvk::pv_locate(g, x, c, t);
    return c;
}

// The filter is exact when (1) every root Newton accepts lies in a cell the raw face mask admits and (2) every
// seed that captures its root lies in the dilated mask. Both are checked from random seeds all over the domain,
// which is where the unfiltered march seeds, against the real mask builder.
void checkAcceptance(const std::string& name, int minCaptured) {
    pv::FieldSet fs = field(name, 40);
    pv::RenderOptions o;
    pvk::pv_render_params p = pv::makeRenderParams(o, fs);
    pv::PvMask raw = pv::computeMask(fs, 0.0);
    pv::PvMask mask = pv::computeMask(fs, p.radius);
    pv::DenseSource src(fs, nullptr);
    pvk::pv_grid g = src.grid();
    const pv::Lattice& L = fs.v.lattice;
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    int accepted = 0, captured = 0, outsideRaw = 0, capturedOutsideMask = 0;
    for (int n = 0; n < 20000; ++n) {
        pvk::vec3 x;
        for (int a = 0; a < 3; ++a) x[a] = float(L.origin[a] + u(rng) * (L.upper()[a] - L.origin[a]));
        pvk::pv_root r = pvk::pv_newton(&src, g, p.newton, x);
        if (r.ok == 0) continue;
        ++accepted;
        // The cubic polish may carry a root into a cell the Bernstein test rejects (the cubic line is not the
        // trilinear one); the mask is exact for the trilinear root it starts from, which decides acceptance.
        pvk::ivec3 rc = cellOf(g, r.x_lin);
        outsideRaw += !raw.at(rc.x, rc.y, rc.z);
        if (!pvk::pv_seed_captures(g, x, r.x_lin, p.radius)) continue;
        ++captured;
        pvk::ivec3 sc = cellOf(g, x);
        capturedOutsideMask += !mask.at(sc.x, sc.y, sc.z);
    }
    INFO(name << ": accepted " << accepted << ", captured " << captured);
    CHECK(outsideRaw == 0);
    CHECK(capturedOutsideMask == 0);
    // Not vacuous: enough seeds found a root near them.
    CHECK(captured >= minCaptured);
}

struct Frame {
    pv::Image img;
    pv::RenderStats stats;
};

// Smooth random flows: a few random Fourier modes per component on the unit cube, with the PV lines they happen to
// have (a property test over fields nobody chose).
pv::FieldSet randomFlow(unsigned seed, int n) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    struct Mode {
        double a, k[3], phase;
    };
    std::vector<Mode> modes[3];
    for (auto& m : modes)
        for (int q = 0; q < 4; ++q) m.push_back({u(rng), {6 * u(rng), 6 * u(rng), 6 * u(rng)}, 3 * u(rng)});
    pv::Lattice L;
    L.dims = {n, n, n};
    L.spacing = {1.0 / (n - 1), 1.0 / (n - 1), 1.0 / (n - 1)};
    pv::Grid v(L, 3);
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const pv::Vec3d x = L.world(i, j, k);
                for (int c = 0; c < 3; ++c) {
                    double s = 0;
                    for (const Mode& m : modes[c]) s += m.a * std::sin(m.k[0] * x[0] + m.k[1] * x[1] + m.k[2] * x[2] + m.phase);
                    v.at(i, j, k)[c] = float(s);
                }
            }
    return pv::deriveFields(v, pv::WChoice::parse("a"));
}

Frame render(const pv::FieldSet& fs, const pv::PvMask& mask, pv::RenderOptions o, int skip) {
    o.skip = skip;
    pv::DenseSource src(fs, &mask);
    Frame f;
    f.img = pv::renderCpu(src, src.grid(), pv::makeRenderParams(o, fs), &f.stats);
    return f;
}

int differing(const pv::Image& a, const pv::Image& b) {
    int n = 0;
    for (std::size_t i = 0; i < a.cls.size(); ++i) {
        bool d = a.cls[i] != b.cls[i] || a.depth[i] != b.depth[i];
        for (int c = 0; c < 4; ++c) d = d || a.rgba[i * 4 + c] != b.rgba[i * 4 + c];
        n += d;
    }
    return n;
}

// Per pixel, class, colour and depth must be identical: the filter only skips seeds that cannot yield a hit.
void checkImages(const pv::FieldSet& fs, const std::string& name, int minTubes, bool cubic = true) {
    pv::RenderOptions o;
    o.cubic = cubic;
    o.width = 72;
    o.height = 60;
    pv::PvMask mask = pv::computeMask(fs, pv::tubeRadius(o, fs.v.lattice));
    Frame none = render(fs, mask, o, pvk::PV_SKIP_NONE);
    Frame masked = render(fs, mask, o, pvk::PV_SKIP_MASK);
    Frame hdda = render(fs, mask, o, pvk::PV_SKIP_HDDA);
    int tubes = 0;
    for (auto c : none.img.cls) tubes += c != pvk::PV_CLASS_NONE;
    INFO(name << ": tube pixels " << tubes << ", seeds none " << none.stats.seeds << " mask " << masked.stats.seeds);
    CHECK(differing(none.img, masked.img) == 0);
    CHECK(differing(masked.img, hdda.img) == 0);
    CHECK(none.stats.hits == masked.stats.hits);
    CHECK(tubes >= minTubes);
    // The comparison must compare something: the filter skips most seeds.
    CHECK(masked.stats.seeds * 2 < none.stats.seeds);
}

}  // namespace

TEST_CASE("accepted roots lie in admitted cells and captured seeds in the mask: stuart", "[skip]") { checkAcceptance("stuart", 200); }
TEST_CASE("accepted roots lie in admitted cells and captured seeds in the mask: tornado", "[skip]") { checkAcceptance("tornado", 200); }
TEST_CASE("accepted roots lie in admitted cells and captured seeds in the mask: abc", "[skip]") { checkAcceptance("abc", 200); }
TEST_CASE("accepted roots lie in admitted cells and captured seeds in the mask: borromean", "[skip]") {
    checkAcceptance("borromean", 120);  // at 40^3 most seeds stall in its far field, where v and w are tiny
}

// Exact per-pixel agreement needs both halves: accepted roots lie in admitted cells (pv_newton), and pv_try_seed
// rejects roots its seed does not capture, so seeds outside the mask cannot wander onto real lines under none.
TEST_CASE("skip none, mask and hdda give the same image: stuart", "[skip]") { checkImages(field("stuart", 48), "stuart", 60); }
TEST_CASE("skip none, mask and hdda give the same image: moving-center", "[skip]") {
    checkImages(field("moving-center", 40), "moving-center", 40);
}
TEST_CASE("skip none, mask and hdda give the same image: tornado", "[skip]") { checkImages(field("tornado", 48), "tornado", 100); }
TEST_CASE("skip none, mask and hdda give the same image: abc", "[skip]") { checkImages(field("abc", 40), "abc", 250); }
TEST_CASE("skip none, mask and hdda give the same image: borromean", "[skip]") {
    checkImages(field("borromean", 48), "borromean", 120);
}
TEST_CASE("skip none, mask and hdda give the same image: burgers", "[skip]") { checkImages(field("burgers", 40), "burgers", 100); }
TEST_CASE("skip none, mask and hdda give the same trilinear image", "[skip]") {
    checkImages(field("tornado", 48), "tornado linear", 100, false);
}

// The filter stays conservative for the cubic tubes on fields nobody chose: the Bernstein test is exact for the
// trilinear roots that decide acceptance, and the polish and the tube projections are functions of those roots.
TEST_CASE("skip none, mask and hdda give the same cubic image on random smooth flows", "[skip]") {
    int withTubes = 0;
    for (unsigned seed = 1; seed <= 8; ++seed) {
        pv::FieldSet fs = randomFlow(seed, 24);
        pv::RenderOptions o;
        o.width = 48;
        o.height = 40;
        pv::PvMask mask = pv::computeMask(fs, pv::tubeRadius(o, fs.v.lattice), 0.0f);
        o.minStrength = 0;
        Frame none = render(fs, mask, o, pvk::PV_SKIP_NONE);
        Frame masked = render(fs, mask, o, pvk::PV_SKIP_MASK);
        Frame hdda = render(fs, mask, o, pvk::PV_SKIP_HDDA);
        int tubes = 0;
        for (auto c : none.img.cls) tubes += c != pvk::PV_CLASS_NONE;
        withTubes += tubes >= 20;
        INFO("flow " << seed << ": tube pixels " << tubes);
        CHECK(differing(none.img, masked.img) == 0);
        CHECK(differing(masked.img, hdda.img) == 0);
        CHECK(none.stats.hits == masked.stats.hits);
    }
    // Not vacuous: most flows show lines.
    CHECK(withTubes >= 6);
}
