// Diagnostic: renders every generator with --skip none, mask and hdda on the CPU and explains each differing pixel.
//
// For a pixel where none and mask differ it re-marches the ray seed by seed with the kernel's own pv_try_seed,
// finds the seed that wins under none, and sorts the pixel by why mask could not reproduce it:
//   spurious   the winning root lies in a cell whose six faces the Bernstein test culls (no PV point there)
//   far-seed   the root's cell is admitted, but the seed lies outside the dilated mask
//   other      the winning seed is active too (the two modes should then agree)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_options.h"
#include "core/dense_source.h"
#include "core/generators.h"
#include "core/mask.h"
#include "bench_common.h"
#include "render/render_options.h"

namespace {

// The seed of the nearest tube hit on one ray under --skip none (no early termination: every seed is tried).
struct Winner {
    bool found = false;
    pvk::vec3 seed;
    pvk::pv_root root;
};

Winner winningSeed(const pvk::FieldSource& src, const pvk::pv_grid& g, const pvk::pv_render_params& p, int px, int py) {
    Winner w;
    pvk::vec3 o = p.cam_pos, d = pvk::pv_camera_ray(p, px, py);
    float t0, t1;
    if (!pvk::pv_ray_box(o, d, p.box_lo, p.box_hi, t0, t1)) return w;
    float best = 1e30f;
    int nsteps = int((t1 - t0) / p.step) + 1;
    for (int i = 0; i < nsteps; ++i) {
        float t = t0 + (float(i) + 0.5f) * p.step;
        if (t > t1) break;
        pvk::vec3 x = o + d * t;
        pvk::ivec3 cell;
        pvk::vec3 lt;
        if (!pvk::pv_locate(g, x, cell, lt)) continue;
        pvk::vec3 n;
        int cls;
        float swirl;
        float th = pvk::pv_try_seed(&src, g, p, o, d, x, t0, t1, best, n, cls, swirl);
        if (th >= 0.0f && th < best) {
            best = th;
            w.found = true;
            w.seed = x;
            w.root = pvk::pv_newton(&src, g, p.newton, x);
        }
    }
    return w;
}

double sineAt(const pvk::FieldSource& src, const pvk::pv_grid& g, pvk::vec3 x, double& vRel, double& wRel,
              double vScale, double wScale) {
    pvk::ivec3 c;
    pvk::vec3 t;
    pvk::pv_locate(g, x, c, t);
    pvk::pv_sample s = pvk::pv_trilinear(src.cell(c), t, g.inv_spacing);
    double nv = pvk::length(s.v), nw = pvk::length(s.w);
    vRel = nv / vScale;
    wRel = nw / wScale;
    if (nv <= 0 || nw <= 0) return 1;
    return pvk::length(pvk::cross(s.v * float(1 / nv), s.w * float(1 / nw)));
}

double rms(const pv::Grid& g) {
    double s = 0;
    for (std::size_t i = 0; i + 2 < g.data.size(); i += 3)
        s += double(g.data[i]) * g.data[i] + double(g.data[i + 1]) * g.data[i + 1] + double(g.data[i + 2]) * g.data[i + 2];
    return std::sqrt(s / double(g.data.size() / 3));
}

struct Diff {
    int cls = 0, colour = 0;
};

Diff compare(const pv::Image& a, const pv::Image& b) {
    Diff d;
    for (std::size_t i = 0; i < a.cls.size(); ++i) {
        d.cls += a.cls[i] != b.cls[i];
        bool c = false;
        for (int k = 0; k < 4; ++k) c = c || a.rgba[i * 4 + k] != b.rgba[i * 4 + k];
        d.colour += c;
    }
    return d;
}

void runOne(const std::string& name, const pvbench::SkipParityOptions& a) {
    pv::FieldSet fs = pv::deriveFields(pv::generate(name, {a.dims, a.dims, a.dims}), pv::WChoice::parse("a"));
    pv::RenderOptions o;
    o.width = o.height = a.size;
    double radius = pv::tubeRadius(o, fs.v.lattice);
    pv::PvMask mask = pv::computeMask(fs, radius);
    pv::PvMask raw = pv::computeMask(fs, 0.0);
    // The frames come from the frame API; the per-ray diagnosis below re-traces single rays through the kernel
    // over the same fields and mask.
    pv::DenseSource src(fs, &mask);
    pvk::pv_grid g = src.grid();
    pv::Image img[3];
    pv::RenderStats st[3];
    pvbench::Backend frames = pvbench::denseBackend("cpu-dense", pvbench::borrowed(fs), o);
    for (int s = 0; s < 3; ++s) {
        o.skip = s;
        pvbench::Frame f = frames.render(o);
        img[s] = std::move(f.image);
        st[s] = f.stats;
    }
    int tubes = 0;
    for (auto c : img[0].cls) tubes += c != pvk::PV_CLASS_NONE;
    int tubesMask = 0;
    for (auto c : img[1].cls) tubesMask += c != pvk::PV_CLASS_NONE;
    Diff nm = compare(img[0], img[1]), mh = compare(img[1], img[2]);

    o.skip = pvk::PV_SKIP_NONE;
    pvk::pv_render_params p = pv::makeRenderParams(o, fs);
    double vScale = rms(fs.v), wScale = rms(fs.w);
    int spurious = 0, farSeed = 0, other = 0, noWinner = 0, maskOnly = 0;
    double maxSine = 0, minSine = 1e30, maxSineFar = 0;
    double minV = 1e30, minW = 1e30;
    for (int y = 0; y < a.size; ++y)
        for (int x = 0; x < a.size; ++x) {
            std::size_t i = std::size_t(y) * a.size + x;
            bool differ = img[0].cls[i] != img[1].cls[i];
            for (int k = 0; k < 4; ++k) differ = differ || img[0].rgba[i * 4 + k] != img[1].rgba[i * 4 + k];
            if (!differ) continue;
            if (img[0].cls[i] == pvk::PV_CLASS_NONE) { ++maskOnly; continue; }
            Winner w = winningSeed(src, g, p, x, y);
            if (!w.found) { ++noWinner; continue; }
            pvk::ivec3 rc, sc;
            pvk::vec3 t;
            pvk::pv_locate(g, w.root.x, rc, t);
            pvk::pv_locate(g, w.seed, sc, t);
            double vr, wr;
            double sine = sineAt(src, g, w.root.x, vr, wr, vScale, wScale);
            if (!raw.at(rc.x, rc.y, rc.z)) {
                ++spurious;
                maxSine = std::max(maxSine, sine);
                minSine = std::min(minSine, sine);
                minV = std::min(minV, vr);
                minW = std::min(minW, wr);
            } else if (!mask.at(sc.x, sc.y, sc.z)) {
                ++farSeed;
                maxSineFar = std::max(maxSineFar, sine);
                if (std::getenv("PV_VERBOSE"))
                    std::printf("  far-seed px %d %d sine %.3g |v| %.3g |w| %.3g res %.3g wander %.3g vox root %g %g %g\n", x, y,
                                sine, vr, wr, w.root.residual, pvk::length(w.root.x - w.seed) / p.voxel, w.root.x.x,
                                w.root.x.y, w.root.x.z);
            } else {
                ++other;
            }
        }
    std::printf("%-14s tubes none %6d mask %6d | none/mask: class %6d colour %6d | mask/hdda: class %d colour %d | "
                "seeds none %llu mask %llu\n",
                name.c_str(), tubes, tubesMask, nm.cls, nm.colour, mh.cls, mh.colour, (unsigned long long)st[0].seeds,
                (unsigned long long)st[1].seeds);
    std::printf("%-14s   causes: spurious %d (sine %.3g..%.3g, min |v|/rms %.3g, min |w|/rms %.3g), far-seed %d "
                "(max sine %.3g), other %d, no-winner %d, mask-only %d\n",
                "", spurious, spurious ? minSine : 0.0, maxSine, spurious ? minV : 0.0, spurious ? minW : 0.0, farSeed,
                maxSineFar, other, noWinner, maskOnly);
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
    pvbench::SkipParityOptions a;
    if (int rc = 0; !pvbench::commandLine(argc, argv, a, rc)) return rc;
    if (a.datasets.empty())
        for (const auto& g : pv::generators()) a.datasets.push_back(g.name);
    try {
        for (const auto& n : a.datasets) runOne(n, a);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pvcast-skip-parity: %s\n", e.what());
        return 1;
    }
    return 0;
}
