// The paper's Table 1 on this machine: baseline extraction, filter precompute and far/close-up fps per skip mode and backend.
#include <unistd.h>

#include <chrono>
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
#include "core/extract.h"
#include "core/line_stats.h"

namespace {

using pvbench::Obj;

struct Args {
    std::vector<std::string> datasets{"stuart", "borromean", "tornado", "moving-center", "abc"};
    // Simulated 2D flows, stacked into space-time: NAME=GLOB:DT (e.g. the cylinder data set's frames), and
    // simulated 3D volumes: NAME=PATH (dt 0; e.g. a step of the sphere data set).
    struct Series {
        std::string name, glob;
        double dt;
    };
    std::vector<Series> series;
    int dims = 128;
    int size = 1000;  // the paper's 1000 x 1000
    pvbench::TimingArgs t;
    bool sparse = true, vulkan = true;
    std::string tmp = std::filesystem::temp_directory_path().string();
};

Args parse(int argc, char** argv) {
    Args a;
    bool sizeSet = false, dimsSet = false, quick = false;
    pvbench::forEachOption(argc, argv, [&](const std::string& s, const std::function<std::string()>& next) {
        if (a.t.take(s, next)) return;
        if (s == "--datasets" || s == "--dataset") a.datasets = pvbench::splitList(next());
        else if (s == "--dims") a.dims = std::stoi(next()), dimsSet = true;
        else if (s == "--size") a.size = std::stoi(next()), sizeSet = true;
        else if (s == "--quick") quick = true;
        else if (s == "--no-sparse") a.sparse = false;
        else if (s == "--no-vulkan") a.vulkan = false;
        else if (s == "--tmp") a.tmp = next();
        else if (s == "--time-series") {
            const std::string spec = next();
            const std::size_t eq = spec.find('='), colon = spec.rfind(':');
            if (eq == std::string::npos || colon == std::string::npos || colon < eq)
                throw std::runtime_error("--time-series wants NAME=GLOB:DT, got " + spec);
            a.series.push_back({spec.substr(0, eq), spec.substr(eq + 1, colon - eq - 1), std::stod(spec.substr(colon + 1))});
        } else if (s == "--volume") {
            const std::string spec = next();
            const std::size_t eq = spec.find('=');
            if (eq == std::string::npos) throw std::runtime_error("--volume wants NAME=PATH, got " + spec);
            a.series.push_back({spec.substr(0, eq), spec.substr(eq + 1), 0.0});
        }
        else if (s == "--help" || s == "-h") {
            std::printf(
                "usage: pvcast-bench-table1 [--datasets a,b,..] [--dims N] [--size PIXELS] [--repeat K] [--quick]\n"
                "                           [--long SECONDS] [--min-seconds S] [--no-sparse] [--no-vulkan] [--tmp DIR]\n"
                "                           [--time-series NAME=GLOB:DT ...] [--volume NAME=PATH ...]\n"
                "  --time-series: also bench 2D frames stacked into space-time (e.g. cylinder=DIR/loc-*.txt:0.015625)\n"
                "  --volume: also bench a simulated 3D field (e.g. sphere=DIR/wake-010.000.txt)\n"
                "%s"
                "  --quick: 64^3, 128x128, 3 repeats, --long 2, --min-seconds 0.5 (explicit options still win)\n",
                pvbench::TimingArgs::kHelp);
            std::exit(0);
        } else throw std::runtime_error("unknown option " + s);
    });
    // Quick mode shrinks what costs time (the skip-none frames grow with pixels x grid edge) but keeps every column.
    if (quick) {
        if (!dimsSet) a.dims = 64;
        if (!sizeSet) a.size = 128;
        a.t.quick();
    }
    if (a.dims < 8 || a.size < 8 || a.t.timing.repeat < 1) throw std::runtime_error("--dims >= 8, --size >= 8, --repeat >= 1");
    return a;
}

double since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Table 1 of Witschi & Günther (VIS 2020), for the data sets this project generates or simulates too.
std::string paperJson() {
    auto row = [](const char* name, const char* dims, double base, double filter, double farW, double farWo, double closeW,
                  double closeWo) {
        Obj o;
        o.str("dataset", name).raw("dims", dims).num("baseline_seconds", base).num("filter_seconds", filter);
        o.num("far_fps_with_filter", farW).num("far_fps_without_filter", farWo);
        o.num("close_fps_with_filter", closeW).num("close_fps_without_filter", closeWo);
        o.num("far_filter_speedup", farW / farWo, "%.3f").num("close_filter_speedup", closeW / closeWo, "%.3f");
        o.num("baseline_over_filter", base / filter, "%.3f");
        return o.json();
    };
    Obj p;
    p.str("label", "paper, NVIDIA IndeX CUDA on an RTX 2080 Ti \xe2\x80\x94 not comparable in absolute terms; compare ratios");
    p.str("hardware", "Intel Core i7-8700K (6 cores, 3.7 GHz), NVIDIA RTX 2080 Ti (11 GB)");
    p.str("settings", "1000x1000, 10 sectional Newton iterations, half-voxel step, v || a, no DVR or LIC");
    p.str("filter_means", "w/ filter = Newton seeded only in mask cells (our skip mask); w/o = every sample (our skip none)");
    p.raw("rows", pvbench::jarr({row("stuart", "[128, 128, 128]", 0.70, 0.07, 11.71, 2.60, 16.15, 3.84),
                                 row("borromean", "[128, 128, 128]", 0.87, 0.07, 10.91, 4.17, 7.85, 2.51),
                                 row("cylinder", "[380, 47, 100]", 1.52, 0.18, 20.73, 7.89, 13.17, 3.98)},
                                ",\n    "));
    return p.json();
}

// One data set: `load` gives v whole for the dense path, `open` a fresh reader of it for the converter. The
// strength criterion (pv::kDefaultMinStrength unless given) applies to the baseline, the mask and the renders.
std::string benchOne(const std::string& name, const std::function<pv::Grid()>& load, const pv::ReaderFactory& open,
                     const Args& a, pvbench::VulkanBench& vk, double minStrength = pv::kDefaultMinStrength) {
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
    int baseRepeat = std::min(a.t.timing.repeat, 3);
    pv::ExtractOptions eo;
    eo.tolerance = 1e-5;
    pv::ExtractResult lines;
    auto strongFaces = [&] {
        pv::FaceFlags f = pv::computeFaceFlags(fs);
        pv::keepStrongFaces(f, fs, minRate);
        return f;
    };
    double flagsS = pvbench::medianSeconds(baseRepeat, [&] { (void)strongFaces(); });
    double baseS = pvbench::medianSeconds(baseRepeat, [&] { lines = pv::extractLines(fs, strongFaces(), eo); });
    pv::PvMask mask;
    double filterS = pvbench::medianSeconds(baseRepeat, [&] { mask = pv::computeMask(fs, radius, minRate); });
    const pv::CorelineRoughness rough = pv::corelineRoughness(lines.lines, fs.v.lattice);
    std::fprintf(stderr, "table1: %s %dx%dx%d: fields %.2f s, baseline %.3f s (%zu lines), filter %.3f s\n", name.c_str(),
                 dims[0], dims[1], dims[2], fieldsS, baseS, lines.lines.size(), filterS);

    Obj r;
    r.str("dataset", name).raw("dims", pvbench::jdims(dims)).num("min_strength", minStrength);
    r.num("fields_seconds", fieldsS, "%.4f").num("face_flags_seconds", flagsS, "%.4f");
    r.num("baseline_seconds", baseS, "%.4f").integer("lines", (long long)lines.lines.size());
    r.integer("faces_kept", (long long)lines.facesKept).integer("face_points", (long long)lines.facePoints);
    r.num("coreline_roughness_cells", rough.rmsCells, "%.5f").integer("roughness_corelines", (long long)rough.lines);
    r.num("filter_seconds", filterS, "%.4f").num("radius_world", radius);
    r.num("active_fraction", mask.activeFraction, "%.5f").num("raw_fraction", mask.rawFraction, "%.5f");

    pv::DenseSource dense(fs, &mask);
    std::vector<pvbench::Backend> backends;
    backends.push_back(pvbench::cpuBackend("cpu-dense", dense, dense.grid(), pv::makeRenderParams(o, fs)));

    // The sparse path: a real .pvb conversion into a temp dir, then the in-core brick source that renders from it.
    // The Vulkan backend reads containers only, so it needs the conversion even under --no-sparse.
    std::string pvbPath = a.tmp + "/pvcast-bench-table1-" + std::to_string(getpid()) + "-" + name + ".pvb";
    std::unique_ptr<pv::PvbFile> file;
    std::unique_ptr<pv::SparseSource> sparse;
    if (a.sparse || vk.available()) {
        pv::ConvertOptions co;
        co.radius = radius;
        co.minStrength = minStrength;
        pv::ConvertStats cs = pv::convertToPvb(open, pvbPath, co);
        auto t1 = std::chrono::steady_clock::now();
        file = std::make_unique<pv::PvbFile>(pvbPath);
        sparse = std::make_unique<pv::SparseSource>(*file);
        double decodeS = since(t1);
        r.num("convert_seconds", cs.totalSeconds, "%.4f").num("sparse_decode_seconds", decodeS, "%.4f");
        r.num("pvb_mb", file->fileBytes() / 1e6, "%.3f").integer("pvb_leaves", (long long)file->leafCount());
        r.num("pvb_active_fraction", cs.activeFraction, "%.5f");
    }
    pvk::pv_render_params sparseBase{};
    if (file) {
        const pv::PvbInfo& info = file->info();
        sparseBase = pv::makeRenderParams(o, info.lattice, pv::dataScales(info));
    }
    if (a.sparse) backends.push_back(pvbench::cpuBackend("cpu-sparse", *sparse, sparse->grid(), sparseBase));
    if (vk.available()) {
        auto t1 = std::chrono::steady_clock::now();
        vk.uploadContainer(*file);
        r.num("vulkan_upload_seconds", since(t1), "%.4f");
        pvbench::Backend b;
        b.name = "vulkan";
        b.base = sparseBase;
        pvk::pv_grid g = sparse->grid();
        b.render = [&vk, g](const pvk::pv_render_params& p) { return vk.render(g, p); };
        backends.push_back(b);
    }

    // Warm every backend once (thread pools, pipeline compilation, first-touch pages) outside the timings.
    for (auto& b : backends) {
        pvk::pv_render_params p = b.base;
        p.width = p.height = 32;
        (void)b.render(p);
    }

    std::vector<std::string> viewsJson;
    const int skips[3] = {pvk::PV_SKIP_NONE, pvk::PV_SKIP_MASK, pvk::PV_SKIP_HDDA};
    for (const auto& view : pvbench::paperViews(fs.v.lattice)) {
        std::vector<pvbench::Config> configs;
        std::vector<pvk::pv_render_params> viewParams;  // per backend: its own lattice with this view's camera
        for (auto& b : backends) {
            pv::RenderOptions vo = o;
            vo.camera = view.camera;
            pvk::pv_render_params p = b.base;
            pv::setupCamera(vo.camera, fs.v.lattice.origin, fs.v.lattice.upper(), p);
            viewParams.push_back(p);
            for (int s : skips) configs.push_back({&b, s, {}, {}});
        }
        pvbench::runInterleaved(
            configs,
            [&](const pvbench::Config& c) {
                pvk::pv_render_params p = viewParams[std::size_t(c.backend - backends.data())];
                p.skip = c.skip;
                return p;
            },
            a.t.timing);

        // Reference images for the parity columns: the same backend without skipping, and the CPU dense frame.
        auto find = [&](const std::string& backend, int skip) -> const pvbench::Config* {
            for (const auto& c : configs)
                if (c.backend->name == backend && c.skip == skip) return &c;
            return nullptr;
        };
        std::vector<std::string> frames;
        Obj speed;
        for (const auto& b : backends) {
            double tNone = find(b.name, pvk::PV_SKIP_NONE)->best();
            double tMask = find(b.name, pvk::PV_SKIP_MASK)->best();
            double tHdda = find(b.name, pvk::PV_SKIP_HDDA)->best();
            Obj sp;
            sp.num("mask_over_none", tNone / tMask, "%.3f").num("hdda_over_none", tNone / tHdda, "%.3f");
            sp.num("hdda_over_mask", tMask / tHdda, "%.3f");
            speed.raw(b.name, sp.json());
            for (int s : skips) {
                const pvbench::Config& c = *find(b.name, s);
                double t = c.best();
                Obj f;
                f.str("backend", b.name).str("skip", pvbench::skipName(s));
                f.num("seconds", t, "%.4f").num("fps", 1.0 / t, "%.4f");
                f.num("median_seconds", pvbench::median(c.seconds), "%.4f");
                std::vector<std::string> all;
                for (double x : c.seconds) all.push_back(pvbench::jnum(x, "%.4f"));
                f.raw("all_seconds", pvbench::jarr(all)).raw("work", pvbench::statsJson(c.last.stats));
                f.num("line_pixel_fraction", pvbench::linePixelFraction(c.last.image), "%.5f");
                pvbench::ImageDiff dn = pvbench::compareImages(c.last.image, find(b.name, pvk::PV_SKIP_NONE)->last.image);
                f.num("class_diff_vs_none", dn.classDiff, "%.6f").num("mean_abs_diff_vs_none", dn.meanAbs, "%.4f");
                if (b.name != "cpu-dense") {
                    pvbench::ImageDiff dd = pvbench::compareImages(c.last.image, find("cpu-dense", s)->last.image);
                    f.boolean("identical_to_cpu_dense", dd.identical).num("class_diff_vs_cpu_dense", dd.classDiff, "%.6f");
                }
                frames.push_back(f.json());
                std::fprintf(stderr, "table1: %s %s %-10s %-4s %8.3f s (%.3f fps)\n", name.c_str(), view.name.c_str(),
                             b.name.c_str(), pvbench::skipName(s), t, 1.0 / t);
            }
        }
        Obj v;
        v.str("view", view.name).raw("camera", pvbench::cameraJson(view.camera)).raw("speedups", speed.json());
        v.raw("frames", pvbench::jarr(frames, ",\n        "));
        viewsJson.push_back(v.json());
    }
    r.raw("views", pvbench::jarr(viewsJson, ",\n      "));
    sparse.reset();
    file.reset();
    if (!pvbPath.empty()) std::filesystem::remove(pvbPath);
    return r.json();
}

}  // namespace

int main(int argc, char** argv) {
    try {
        Args a = parse(argc, argv);
        pvbench::VulkanBench vk(a.vulkan);
        Obj settings;
        settings.raw("size", "[" + std::to_string(a.size) + ", " + std::to_string(a.size) + "]");
        settings.integer("newton_iterations", 10).num("step_voxels", 0.5).str("w", "a").boolean("dvr", false);
        settings.str("radius", "one voxel (largest spacing); the mask is dilated by it").integer("repeat", a.t.timing.repeat);
        settings.num("long_seconds", a.t.timing.longSeconds).num("min_seconds", a.t.timing.minSeconds);
        settings.num("baseline_tolerance", 1e-5);
        settings.str("timing", a.t.timing.describe());
        std::printf("{\"benchmark\": \"table1\", \"machine\": %s,\n \"vulkan\": %s,\n \"settings\": %s,\n \"paper\": %s,\n"
                    " \"results\": [\n",
                    pvbench::machineJsonWithVulkan(vk).c_str(), vk.json().c_str(), settings.json().c_str(),
                    paperJson().c_str());
        std::fflush(stdout);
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
                // Simulated data, side by side without and with the strength criterion: its noise is what the
                // criterion removes. v is read once for both rows.
                auto v = std::make_shared<pv::Grid>(load());
                load = [v] { return *v; };
                std::printf("  %s,\n", benchOne(name + "-unfiltered", load, open, a, vk, 0.0).c_str());
            }
            std::printf("  %s%s\n", benchOne(name, load, open, a, vk).c_str(), i + 1 < total ? "," : "");
            std::fflush(stdout);
        }
        std::printf("]}\n");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pvcast-bench-table1: error: %s\n", e.what());
        return 1;
    }
}
