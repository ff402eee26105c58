// The paper's Table 1 on this machine: baseline extraction, filter precompute and far/close-up fps per skip mode and backend.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_common.h"
#include "converter/convert.h"
#include "converter/generator_reader.h"
#include "container/extract_lines.h"
#include "core/clock.h"
#include "core/line_stats.h"

namespace {

using pvbench::Json;
using pvbench::num;

using pv::since;

// Table 1 of Witschi & Günther (VIS 2020), for the data sets this project generates or simulates too.
Json paperJson() {
    auto row = [](const char* name, pv::Dims dims, double base, double filter, double farW, double farWo, double closeW,
                  double closeWo) {
        Json o;
        o["dataset"] = name;
        o["dims"] = pvbench::dims3(dims);
        o["baseline_seconds"] = num(base);
        o["filter_seconds"] = num(filter);
        o["far_fps_with_filter"] = num(farW);
        o["far_fps_without_filter"] = num(farWo);
        o["close_fps_with_filter"] = num(closeW);
        o["close_fps_without_filter"] = num(closeWo);
        o["far_filter_speedup"] = num(farW / farWo, "%.3f");
        o["close_filter_speedup"] = num(closeW / closeWo, "%.3f");
        o["baseline_over_filter"] = num(base / filter, "%.3f");
        return o;
    };
    Json p;
    p["label"] = "paper, NVIDIA IndeX CUDA on an RTX 2080 Ti \xe2\x80\x94 not comparable in absolute terms; compare ratios";
    p["hardware"] = "Intel Core i7-8700K (6 cores, 3.7 GHz), NVIDIA RTX 2080 Ti (11 GB)";
    p["settings"] = "1000x1000, 10 sectional Newton iterations, half-voxel step, v || a, no DVR or LIC";
    p["filter_means"] = "w/ filter = Newton seeded only in mask cells (our skip mask); w/o = every sample (our skip none)";
    p["rows"] = Json::array({row("stuart", {128, 128, 128}, 0.70, 0.07, 11.71, 2.60, 16.15, 3.84),
                             row("borromean", {128, 128, 128}, 0.87, 0.07, 10.91, 4.17, 7.85, 2.51),
                             row("cylinder", {380, 47, 100}, 1.52, 0.18, 20.73, 7.89, 13.17, 3.98)});
    return p;
}

// One data set: `load` gives v whole for the dense path, `open` a fresh reader of it for the converter. The
// strength criterion (pv::kDefaultMinStrength unless given) applies to the baseline, the mask and the renders.
Json benchOne(const std::string& name, const std::function<pv::Grid()>& load, const pv::ReaderFactory& open,
              const pvbench::Table1Options& a, pvbench::VulkanBench& vk, double minStrength = pv::kDefaultMinStrength) {
    auto t0 = std::chrono::steady_clock::now();
    pv::FieldSet fs = pv::deriveFields(load(), pv::WChoice::parse("a"));
    const pv::Dims dims = fs.v.lattice.dims;
    double fieldsS = since(t0);

    pv::RenderOptions o;
    o.width = o.height = a.size;
    o.iterations = 10;
    o.stepVoxels = 0.5;
    o.dvr = false;
    o.minStrength = minStrength;
    const double radius = pv::tubeRadius(o, fs.v.lattice);
    const float minRate = pv::makeRenderParams(o, fs).newton.min_rate;

    // The baseline: Bernstein face flags plus subdivision to 1e-5, as the paper's "PV baseline" column.
    int baseRepeat = std::min(a.timing.repeat, 3);
    pv::LineOptions lo;
    lo.tolerance = 1e-5;
    lo.minStrength = minStrength;
    pv::ExtractResult lines;
    auto strongFaces = [&] {
        pv::FaceFlags f = pv::computeFaceFlags(fs);
        pv::keepStrongFaces(f, fs, minRate);
        return f;
    };
    double flagsS = pvbench::medianSeconds(baseRepeat, [&] { (void)strongFaces(); });
    double baseS = pvbench::medianSeconds(baseRepeat, [&] { lines = pv::extractFieldLines(fs, lo); });
    pv::PvMask mask;
    double filterS = pvbench::medianSeconds(baseRepeat, [&] { mask = pv::computeMask(fs, radius, minRate); });
    const pv::CorelineRoughness rough = pv::corelineRoughness(lines.lines, fs.v.lattice);
    std::fprintf(stderr, "table1: %s %dx%dx%d: fields %.2f s, baseline %.3f s (%zu lines), filter %.3f s\n", name.c_str(),
                 dims[0], dims[1], dims[2], fieldsS, baseS, lines.lines.size(), filterS);

    Json r;
    r["dataset"] = name;
    r["dims"] = pvbench::dims3(dims);
    r["min_strength"] = num(minStrength);
    r["fields_seconds"] = num(fieldsS, "%.4f");
    r["face_flags_seconds"] = num(flagsS, "%.4f");
    r["baseline_seconds"] = num(baseS, "%.4f");
    r["lines"] = lines.lines.size();
    r["faces_kept"] = lines.facesKept;
    r["face_points"] = lines.facePoints;
    r["coreline_roughness_cells"] = num(rough.rmsCells, "%.5f");
    r["roughness_corelines"] = rough.lines;
    r["filter_seconds"] = num(filterS, "%.4f");
    r["radius_world"] = num(radius);
    r["active_fraction"] = num(mask.activeFraction, "%.5f");
    r["raw_fraction"] = num(mask.rawFraction, "%.5f");

    auto fields = std::make_shared<const pv::FieldSet>(std::move(fs));
    std::vector<pvbench::Backend> backends;
    backends.push_back(pvbench::denseBackend("cpu-dense", fields, o));

    // The sparse path: a real .pvb conversion into a temp dir, then renders from it through the frame API. The
    // Vulkan backend reads containers only, so it needs the conversion even under --no-sparse.
    std::string pvbPath = a.tmp + "/pvcast-bench-table1-" + std::to_string(getpid()) + "-" + name + ".pvb";
    std::shared_ptr<const pv::PvbFile> file;
    if (a.sparse || vk.available()) {
        pv::ConvertOptions co;
        co.radius = radius;
        co.minStrength = minStrength;
        pv::ConvertStats cs = pv::convertToPvb(open, pvbPath, co);
        file = std::make_shared<const pv::PvbFile>(pvbPath);
        r["convert_seconds"] = num(cs.totalSeconds, "%.4f");
        r["pvb_mb"] = num(file->fileBytes() / 1e6, "%.3f");
        r["pvb_leaves"] = file->leafCount();
        r["pvb_active_fraction"] = num(cs.activeFraction, "%.5f");
    }
    if (a.sparse) backends.push_back(pvbench::containerBackend("cpu-sparse", file, "cpu", o));
    if (vk.available()) backends.push_back(vk.backend("vulkan", file, o));

    // Warm every backend once (the mask, decoding, upload, thread pools, pipeline compilation, first-touch pages)
    // outside the timings.
    for (auto& b : backends) {
        const double prepare = pvbench::warm(b).prepareSeconds;
        if (b.name == "cpu-sparse") r["sparse_decode_seconds"] = num(prepare, "%.4f");
        if (b.name == "vulkan") r["vulkan_upload_seconds"] = num(prepare, "%.4f");
    }

    Json viewsJson = Json::array();
    const int skips[3] = {pvk::PV_SKIP_NONE, pvk::PV_SKIP_MASK, pvk::PV_SKIP_HDDA};
    for (const auto& view : pvbench::paperViews(fields->v.lattice)) {
        std::vector<pvbench::Config> configs;
        for (auto& b : backends)
            for (int s : skips) configs.push_back({&b, s, {}, {}});
        pvbench::runInterleaved(
            configs,
            [&](const pvbench::Config& c) {
                pv::RenderOptions vo = c.backend->base;
                vo.camera = view.camera;
                vo.skip = c.skip;
                return vo;
            },
            a.timing);

        // Reference images for the parity columns: the same backend without skipping, and the CPU dense frame.
        auto find = [&](const std::string& backend, int skip) -> const pvbench::Config* {
            for (const auto& c : configs)
                if (c.backend->name == backend && c.skip == skip) return &c;
            return nullptr;
        };
        Json frames = Json::array();
        Json speed;
        for (const auto& b : backends) {
            double tNone = find(b.name, pvk::PV_SKIP_NONE)->best();
            double tMask = find(b.name, pvk::PV_SKIP_MASK)->best();
            double tHdda = find(b.name, pvk::PV_SKIP_HDDA)->best();
            Json& sp = speed[b.name];
            sp["mask_over_none"] = num(tNone / tMask, "%.3f");
            sp["hdda_over_none"] = num(tNone / tHdda, "%.3f");
            sp["hdda_over_mask"] = num(tMask / tHdda, "%.3f");
            for (int s : skips) {
                const pvbench::Config& c = *find(b.name, s);
                double t = c.best();
                Json f;
                f["backend"] = b.name;
                f["skip"] = pvbench::skipName(s);
                f["seconds"] = num(t, "%.4f");
                f["fps"] = num(1.0 / t, "%.4f");
                f["median_seconds"] = num(pvbench::median(c.seconds), "%.4f");
                Json& all = f["all_seconds"] = Json::array();
                for (double x : c.seconds) all.push_back(num(x, "%.4f"));
                f["work"] = pvbench::statsJson(c.last.stats);
                f["line_pixel_fraction"] = num(pvbench::linePixelFraction(c.last.image), "%.5f");
                pvbench::ImageDiff dn = pvbench::compareImages(c.last.image, find(b.name, pvk::PV_SKIP_NONE)->last.image);
                f["class_diff_vs_none"] = num(dn.classDiff, "%.6f");
                f["mean_abs_diff_vs_none"] = num(dn.meanAbs, "%.4f");
                if (b.name != "cpu-dense") {
                    pvbench::ImageDiff dd = pvbench::compareImages(c.last.image, find("cpu-dense", s)->last.image);
                    f["identical_to_cpu_dense"] = dd.identical;
                    f["class_diff_vs_cpu_dense"] = num(dd.classDiff, "%.6f");
                }
                frames.push_back(f);
                std::fprintf(stderr, "table1: %s %s %-10s %-4s %8.3f s (%.3f fps)\n", name.c_str(), view.name.c_str(),
                             b.name.c_str(), pvbench::skipName(s), t, 1.0 / t);
            }
        }
        Json v;
        v["view"] = view.name;
        v["camera"] = pvbench::cameraJson(view.camera);
        v["speedups"] = speed;
        v["frames"] = frames;
        viewsJson.push_back(v);
    }
    r["views"] = viewsJson;
    backends.clear();
    file.reset();
    if (!pvbPath.empty()) std::filesystem::remove(pvbPath);
    return r;
}

}  // namespace

int main(int argc, char** argv) {
    pvbench::Table1Options a;
    if (int rc = 0; !pvbench::commandLine(argc, argv, a, rc)) return rc;
    try {
        pvbench::VulkanBench vk(a.vulkan);
        Json settings;
        settings["size"] = {a.size, a.size};
        settings["newton_iterations"] = 10;
        settings["step_voxels"] = num(0.5);
        settings["w"] = "a";
        settings["dvr"] = false;
        settings["radius"] = "one voxel (largest spacing); the mask is dilated by it";
        settings["repeat"] = a.timing.repeat;
        settings["long_seconds"] = num(a.timing.longSeconds);
        settings["min_seconds"] = num(a.timing.minSeconds);
        settings["baseline_tolerance"] = num(1e-5);
        settings["timing"] = a.timing.describe();
        pvbench::StreamedObject out;
        out.member("benchmark", "table1");
        out.member("machine", pvbench::machineJsonWithVulkan(vk));
        out.member("vulkan", vk.json());
        out.member("settings", settings);
        out.member("paper", paperJson());
        out.beginArray("results");
        const std::size_t total = a.datasets.size() + a.series.size();
        for (std::size_t i = 0; i < total; ++i) {
            std::string name;
            pv::ReaderFactory open;
            std::function<pv::Grid()> load;
            if (i < a.datasets.size()) {
                name = a.datasets[i];
                if (!pv::findGenerator(name)) throw std::runtime_error("unknown data set " + name);
                const pv::Dims dims{a.dims, a.dims, a.dims};
                open = [name, dims] { return pv::openGenerator(name, dims, 0.0); };
                load = [name, dims] { return pv::generate(name, dims); };
            } else {
                const auto& s = a.series[i - a.datasets.size()];
                name = s.name;
                pv::ReaderOptions ro;
                ro.dt = s.dt;
                if (s.dt > 0) open = [frames = pv::expandFrameList(s.glob), ro] { return pv::openTimeSeries(frames, ro); };
                else open = [path = s.glob, ro] { return pv::openVolume(path, ro); };
                load = [open] { return pv::readVolume(*open()); };
            }
            if (i >= a.datasets.size()) {
                // Simulated data: first without the strength criterion, to show what the lines of nearly uniform flow
                // cost and what the criterion removes. v is read once for both rows.
                auto v = std::make_shared<pv::Grid>(load());
                load = [v] { return *v; };
                out.element(benchOne(name + "-unfiltered", load, open, a, vk, 0.0));
            }
            out.element(benchOne(name, load, open, a, vk));
        }
        out.endArray();
        out.finish();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pvcast-bench-table1: error: %s\n", e.what());
        return 1;
    }
}
