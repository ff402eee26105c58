// Adaptive empty-space skipping: speed-up vs active fraction, viewport and grid scaling, and image quality vs ray step.
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_common.h"
#include "core/clock.h"

namespace {

using pvbench::Json;
using pvbench::num;

std::shared_ptr<const pv::FieldSet> fieldsFor(const std::string& name, int n) {
    return std::make_shared<const pv::FieldSet>(pv::deriveFields(pv::generate(name, {n, n, n}), pv::WChoice::parse("a")));
}

double maxSpacing(const pv::Lattice& L) { return std::max({L.spacing[0], L.spacing[1], L.spacing[2]}); }

using pvbench::timeSkips;
using pvbench::warm;

// (a) The tube radius sets the mask dilation, so sweeping it sweeps the active fraction at a fixed view.
Json radiusSweep(const pvbench::AdaptiveOptions& a) {
    Json sets = Json::array();
    for (const auto& name : a.sweepSets) {
        auto fs = fieldsFor(name, a.dims);
        Json points = Json::array();
        for (double rv : a.radii) {
            pv::RenderOptions o;
            o.width = o.height = a.size;
            o.radius = rv * maxSpacing(fs->v.lattice);
            // A renderer per radius: each computes its mask at its own radius in the warm-up frame.
            pvbench::Backend b = pvbench::denseBackend("cpu-dense", fs, o);
            const pv::FrameStats mask = warm(b);
            auto cs = timeSkips(b, b.base, {pvk::PV_SKIP_NONE, pvk::PV_SKIP_MASK, pvk::PV_SKIP_HDDA}, a.timing);
            double tn = cs[0].best(), tm = cs[1].best(),
                   th = cs[2].best();
            Json p;
            p["radius_voxels"] = num(rv);
            p["radius_world"] = num(o.radius);
            p["active_fraction"] = num(mask.activeFraction, "%.5f");
            p["raw_fraction"] = num(mask.rawFraction, "%.5f");
            p["none_seconds"] = num(tn, "%.4f");
            p["mask_seconds"] = num(tm, "%.4f");
            p["hdda_seconds"] = num(th, "%.4f");
            p["mask_over_none"] = num(tn / tm, "%.3f");
            p["hdda_over_none"] = num(tn / th, "%.3f");
            p["hdda_over_mask"] = num(tm / th, "%.3f");
            p["work_none"] = pvbench::statsJson(cs[0].last.stats);
            p["work_hdda"] = pvbench::statsJson(cs[2].last.stats);
            p["class_diff_hdda_vs_none"] = num(pvbench::compareImages(cs[2].last.image, cs[0].last.image).classDiff, "%.6f");
            points.push_back(p);
            std::fprintf(stderr, "adaptive: radius %s %.2f vox: active %.4f, none %.3f s, mask %.3f s, hdda %.3f s\n",
                         name.c_str(), rv, mask.activeFraction, tn, tm, th);
        }
        sets.push_back(Json{{"dataset", name}, {"dims", a.dims}, {"size", a.size}, {"view", "far"}, {"points", points}});
    }
    return sets;
}

// (b1) Pixels: the same field and view at growing image sizes.
Json viewportScaling(const pvbench::AdaptiveOptions& a) {
    pv::RenderOptions o;
    pvbench::Backend b = pvbench::denseBackend("cpu-dense", fieldsFor(a.scaleSet, a.dims), o);
    warm(b);
    Json points = Json::array();
    for (int n : a.viewports) {
        o.width = o.height = n;
        auto cs = timeSkips(b, o, {pvk::PV_SKIP_NONE, pvk::PV_SKIP_HDDA}, a.timing);
        double tn = cs[0].best(), th = cs[1].best();
        Json p;
        p["size"] = n;
        p["none_seconds"] = num(tn, "%.4f");
        p["hdda_seconds"] = num(th, "%.4f");
        p["none_fps"] = num(1 / tn, "%.4f");
        p["hdda_fps"] = num(1 / th, "%.4f");
        p["hdda_over_none"] = num(tn / th, "%.3f");
        p["hdda_mpixels_per_second"] = num(double(n) * n / th / 1e6, "%.4f");
        p["work_hdda"] = pvbench::statsJson(cs[1].last.stats);
        points.push_back(p);
        std::fprintf(stderr, "adaptive: viewport %d^2: none %.3f s, hdda %.3f s\n", n, tn, th);
    }
    return Json{{"dataset", a.scaleSet}, {"dims", a.dims}, {"view", "far"}, {"points", points}};
}

// (b2) Voxels: the same view and image size over growing grids; memory is checked first so 512^3 never swaps.
Json gridScaling(const pvbench::AdaptiveOptions& a) {
    Json points = Json::array();
    for (int n : a.grids) {
        pv::Dims d{n, n, n};
        double need = pvbench::denseBytesNeeded(d), have = pvbench::memAvailableBytes();
        if (need > 0.8 * have) {
            char why[128];
            std::snprintf(why, sizeof why, "needs about %.1f GB, %.1f GB available", need / 1e9, have / 1e9);
            Json p;
            p["dims"] = n;
            p["skipped"] = why;
            points.push_back(p);
            std::fprintf(stderr, "adaptive: grid %d^3 skipped (memory)\n", n);
            continue;
        }
        auto t0 = pv::Clock::now();
        auto fs = fieldsFor(a.scaleSet, n);
        double fieldsS = pv::since(t0);
        pv::RenderOptions o;
        o.width = o.height = a.size;
        // One world radius for every grid (a voxel of the 128^3 grid), so each frame shows the same tubes and only
        // the voxel count changes; the mask dilation in cells grows with n accordingly.
        const pv::GeneratorInfo* g = pv::findGenerator(a.scaleSet);
        o.radius = std::max({g->hi[0] - g->lo[0], g->hi[1] - g->lo[1], g->hi[2] - g->lo[2]}) / 127.0;
        pvbench::Backend b = pvbench::denseBackend("cpu-dense", fs, o);
        const pv::FrameStats mask = warm(b);  // the warm-up frame computes the mask
        const double maskS = mask.prepareSeconds;
        auto cs = timeSkips(b, b.base, {pvk::PV_SKIP_NONE, pvk::PV_SKIP_HDDA}, a.timing);
        double tn = cs[0].best(), th = cs[1].best();
        Json p;
        p["dims"] = n;
        p["fields_seconds"] = num(fieldsS, "%.4f");
        p["mask_seconds"] = num(maskS, "%.4f");
        p["radius_world"] = num(o.radius);
        p["active_fraction"] = num(mask.activeFraction, "%.5f");
        p["none_seconds"] = num(tn, "%.4f");
        p["hdda_seconds"] = num(th, "%.4f");
        p["hdda_over_none"] = num(tn / th, "%.3f");
        p["work_none"] = pvbench::statsJson(cs[0].last.stats);
        p["work_hdda"] = pvbench::statsJson(cs[1].last.stats);
        points.push_back(p);
        std::fprintf(stderr, "adaptive: grid %d^3: none %.3f s, hdda %.3f s\n", n, tn, th);
    }
    return Json{{"dataset", a.scaleSet}, {"size", a.size}, {"view", "far"}, {"points", points}};
}

// (c) What a coarser ray step costs in image quality, against a quarter-voxel reference rendered in the same run.
Json stepQuality(const pvbench::AdaptiveOptions& a) {
    Json sets = Json::array();
    for (const auto& name : a.sweepSets) {
        pv::RenderOptions o;
        o.width = o.height = a.size;
        o.stepVoxels = a.refStep;
        pvbench::Backend b = pvbench::denseBackend("cpu-dense", fieldsFor(name, a.dims), o);
        warm(b);
        pvbench::Frame ref = b.render(b.base);
        // One config per step, all hdda; the step lives in the options, so configs are told apart by index.
        std::vector<pvbench::Config> cs;
        std::vector<pv::RenderOptions> ps;
        for (double st : a.steps) {
            o.stepVoxels = st;
            o.skip = pvk::PV_SKIP_HDDA;
            ps.push_back(o);
            cs.push_back({&b, pvk::PV_SKIP_HDDA, {}, {}});
        }
        pvbench::runInterleaved(
            cs, [&](const pvbench::Config& c) { return ps[std::size_t(&c - cs.data())]; }, a.timing);
        Json points = Json::array();
        for (std::size_t i = 0; i < a.steps.size(); ++i) {
            pvbench::ImageDiff d = pvbench::compareImages(cs[i].last.image, ref.image);
            double t = cs[i].best();
            Json p;
            p["step_voxels"] = num(a.steps[i]);
            p["seconds"] = num(t, "%.4f");
            p["fps"] = num(1 / t, "%.4f");
            p["mean_abs_diff"] = num(d.meanAbs, "%.4f");
            p["class_diff_fraction"] = num(d.classDiff, "%.6f");
            p["class_diff_of_line_pixels"] = num(d.classDiffOfLines, "%.5f");
            p["line_pixel_fraction"] = num(pvbench::linePixelFraction(cs[i].last.image), "%.5f");
            p["work"] = pvbench::statsJson(cs[i].last.stats);
            points.push_back(p);
            std::fprintf(stderr, "adaptive: step %s %.2f vox: %.3f s, mean |diff| %.3f, class diff %.5f\n", name.c_str(),
                         a.steps[i], t, d.meanAbs, d.classDiff);
        }
        Json s;
        s["dataset"] = name;
        s["dims"] = a.dims;
        s["size"] = a.size;
        s["view"] = "far";
        s["skip"] = "hdda";
        s["reference_step_voxels"] = num(a.refStep);
        s["reference_seconds"] = num(ref.stats.seconds, "%.4f");
        s["points"] = points;
        sets.push_back(s);
    }
    return sets;
}

}  // namespace

int main(int argc, char** argv) {
    pvbench::AdaptiveOptions a;
    if (int rc = 0; !pvbench::commandLine(argc, argv, a, rc)) return rc;
    try {
        for (const auto& n : a.sweepSets)
            if (!pv::findGenerator(n)) throw std::runtime_error("unknown data set " + n);
        if (!pv::findGenerator(a.scaleSet)) throw std::runtime_error("unknown data set " + a.scaleSet);
        Json settings;
        settings["dims"] = a.dims;
        settings["size"] = a.size;
        settings["repeat"] = a.timing.repeat;
        settings["long_seconds"] = num(a.timing.longSeconds);
        settings["min_seconds"] = num(a.timing.minSeconds);
        settings["newton_iterations"] = 10;
        settings["step_voxels"] = num(0.5);
        settings["w"] = "a";
        settings["dvr"] = false;
        settings["backend"] = "cpu-dense (TBB)";
        settings["timing"] = a.timing.describe();
        pvbench::StreamedObject out;
        out.member("benchmark", "adaptive");
        out.member("machine", pvbench::machineJson());
        out.member("settings", settings);
        // Each section prints as soon as it is done, so a long full run shows its progress in the file too.
        if (a.wants("radius")) out.member("radius_sweep", radiusSweep(a));
        if (a.wants("viewport")) out.member("viewport_scaling", viewportScaling(a));
        if (a.wants("grid")) out.member("grid_scaling", gridScaling(a));
        if (a.wants("quality")) out.member("step_quality", stepQuality(a));
        out.finish();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pvcast-bench-adaptive: error: %s\n", e.what());
        return 1;
    }
}
