// Interaction benchmark of progressive refinement: per data set, the full frame against the passes that converge
// to it, and the coarse frames an orbit shows; optionally the viewer itself under Xvfb (frames presented, UI drawn).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "converter/convert.h"
#include "converter/generator_reader.h"
#include "core/clock.h"
#include "input/scene.h"
#include "machine_info.h"
#include "render/camera_control.h"
#include "render/progressive.h"

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

using pv::Clock;
using pv::since;

struct Options {
    std::vector<std::string> datasets{"stuart", "moving-center", "tornado", "abc", "borromean"};
    int dims = 128, size = 512, coarse = 4, orbitFrames = 20, repeat = 3;
    double orbitDegrees = 60;
    std::string backend = "vulkan", device = "llvmpipe";
    std::string cylinder;        // a cylinder .pvb (./run dataset cylinder); skipped when empty
    std::vector<std::string> containers;  // NAME=FILE.pvb: more real-data rows (a TGV step, any container)
    int pagedDims = 512;         // tornado converted at this size and paged under pagedBudget (0: skip)
    double pagedBudget = 64;     // MiB
    double hostCache = 256;      // MiB: --host-cache of every case
    std::string pagedContainer;  // an existing container for the paged case instead of converting tornado
    std::string viewer;          // the pvcast binary: also time the viewer's own frames under xvfb-run
};

struct Case {
    std::string name;
    pv::InputOptions in;
    double budget = 0;  // --vram-budget MiB (0: the default)
};

// The machine's 1-minute load average (these machines are shared: every row records the load it ran under).
double loadAverage() {
    std::ifstream in("/proc/loadavg");
    double l = -1;
    in >> l;
    return l;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[v.size() / 2];
}

// The frame API side: what the viewer's render calls cost without a window.
json measureFrames(const Options& o, const Case& c, std::string& device, std::string& driver) {
    pv::RendererOptions ro;
    ro.backend = o.backend;
    ro.device = o.device;
    ro.vramBudgetMiB = c.budget;
    ro.hostCacheMiB = o.hostCache;
    pv::FrameRenderer r(pv::openScene(c.in, false, false), ro);
    device = r.deviceName();
    driver = r.driverName();
    pv::RenderOptions far;
    far.width = far.height = o.size;
    auto t = Clock::now();
    const pv::Frame first = r.render(far);  // loads, uploads and compiles: not part of any figure below
    const double firstSeconds = since(t);
    std::vector<double> full, converge, coarse, interaction;
    bool identical = true;
    pv::RenderOptions moving = far;
    const pv::Lattice& L = r.lattice();
    moving.camera = pv::resolveCamera(far.camera, L.origin, L.upper());
    for (int rep = 0; rep < o.repeat; ++rep) {
        t = Clock::now();
        const pv::Frame f = r.render(far);
        full.push_back(since(t));
        pv::ProgressiveFrame pf(o.coarse);
        t = Clock::now();
        for (int k = 0; !pf.converged(); ++k) {
            const auto tp = Clock::now();
            pf.step(r, far);
            pf.preview();
            if (k == 0) coarse.push_back(since(tp));
        }
        converge.push_back(since(t));
        identical = identical && pf.image().rgba == f.image.rgba && pf.image().cls == f.image.cls;
        // An orbit: every frame a new camera, so every frame shows a fresh coarse pass.
        for (int k = 0; k < o.orbitFrames; ++k) {
            moving.camera = pv::orbit(moving.camera, o.orbitDegrees / o.orbitFrames, 0);
            t = Clock::now();
            pf.step(r, moving);
            pf.preview();
            interaction.push_back(since(t));
        }
    }
    const double fullBest = *std::min_element(full.begin(), full.end());
    const double convBest = *std::min_element(converge.begin(), converge.end());
    json j;
    j["first_frame_seconds"] = firstSeconds;
    j["paged"] = first.stats.paging.paged;
    j["full_frame_seconds"] = fullBest;
    j["converge_seconds"] = convBest;
    j["converge_over_full"] = convBest / fullBest;
    j["coarse_pass_seconds_median"] = median(coarse);
    j["interaction_frame_ms_max"] = 1e3 * *std::max_element(interaction.begin(), interaction.end());
    j["interaction_frame_ms_median"] = 1e3 * median(interaction);
    j["interaction_frames"] = interaction.size();
    j["converged_equals_full"] = identical;
    std::fprintf(stderr, "%-14s full %.3f s, converged %.3f s (%.2fx), orbit frames median %.1f ms, max %.1f ms%s\n",
                 c.name.c_str(), fullBest, convBest, convBest / fullBest, 1e3 * median(interaction),
                 1e3 * *std::max_element(interaction.begin(), interaction.end()), identical ? "" : "  IMAGES DIFFER");
    return j;
}

// The viewer under Xvfb: its frame log gives every presented frame's time, ImGui and the present included.
// A case's name as a file name part: case names hold spaces and carets ("stuart 128^3"), and the command below
// goes through a shell.
std::string slug(const std::string& name) {
    std::string s = name;
    for (char& ch : s)
        if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-') ch = '-';
    return s;
}

json measureViewer(const Options& o, const Case& c, const fs::path& dir) {
    const fs::path script = dir / "orbit.txt", log = dir / ("frames-" + slug(c.name) + ".jsonl");
    std::ofstream(script) << "wait\norbit " << o.orbitDegrees << " 0 " << o.orbitFrames << "\nwait\nquit\n";
    std::string cmd = "xvfb-run -a -n " + std::to_string(100 + ::getpid() % 800) + " " + o.viewer + " view " + c.in.input + " --width " + std::to_string(o.size) + " --height " +
                      std::to_string(o.size) + " --backend " + o.backend + " --coarse-stride " + std::to_string(o.coarse) +
                      " --script " + script.string() + " --frame-log " + log.string() + " -q";
    if (c.in.dims[0] > 0)
        cmd += " --dims " + std::to_string(c.in.dims[0]) + " " + std::to_string(c.in.dims[1]) + " " + std::to_string(c.in.dims[2]);
    if (!o.device.empty()) cmd += " --device " + o.device;
    if (c.budget > 0) cmd += " --vram-budget " + std::to_string(c.budget);
    json j;
    if (std::system((cmd + " >/dev/null 2>" + (dir / "viewer.err").string()).c_str()) != 0) {
        std::ifstream err(dir / "viewer.err");
        std::string line;
        std::getline(err, line);
        j["error"] = line;
        return j;
    }
    std::vector<json> frames;
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);) frames.push_back(json::parse(line));
    // The orbit's frames: interaction frames after the first view converged.
    std::vector<double> orbit;
    bool converged = false;
    double convergeSeconds = 0;
    for (const json& f : frames) {
        if (converged && f["interaction"].get<bool>()) orbit.push_back(f["frame_ms"].get<double>());
        if (f.contains("converged_s")) converged = true, convergeSeconds = f["converged_s"].get<double>();
    }
    j["interaction_frames"] = orbit.size();
    j["interaction_frame_ms_max"] = orbit.empty() ? 0 : *std::max_element(orbit.begin(), orbit.end());
    j["interaction_frame_ms_median"] = median(orbit);
    j["converge_seconds_after_orbit"] = convergeSeconds;
    std::fprintf(stderr, "%-14s viewer: orbit frames median %.1f ms, max %.1f ms; converged %.3f s after the orbit\n",
                 c.name.c_str(), median(orbit), orbit.empty() ? 0 : *std::max_element(orbit.begin(), orbit.end()), convergeSeconds);
    return j;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    CLI::App app{"Progressive refinement against full frames, and the viewer's interaction frames"};
    app.add_option("--datasets", o.datasets, "analytic data sets")->delimiter(',')->capture_default_str();
    app.add_option("--dims", o.dims, "grid nodes per axis of the analytic sets")->capture_default_str()->check(CLI::Range(8, 1024));
    app.add_option("--size", o.size, "frame width and height")->capture_default_str()->check(CLI::Range(16, 4096));
    app.add_option("--coarse-stride", o.coarse, "the first pass's stride")->capture_default_str();
    app.add_option("--orbit-frames", o.orbitFrames, "interaction frames of the orbit")->capture_default_str()->check(CLI::Range(1, 10000));
    app.add_option("--orbit-degrees", o.orbitDegrees, "azimuth the orbit turns")->capture_default_str();
    app.add_option("--repeat", o.repeat, "interleaved repetitions (fastest full and converged frames)")->capture_default_str()->check(CLI::Range(1, 100));
    app.add_option("--backend", o.backend, "vulkan or cpu")->capture_default_str();
    app.add_option("--device", o.device, "Vulkan device index or name part")->capture_default_str();
    app.add_option("--cylinder", o.cylinder, "the Gerris cylinder container (./run dataset cylinder)");
    app.add_option("--container", o.containers, "NAME=FILE.pvb: a real-data row (repeatable), e.g. a TGV step");
    app.add_option("--paged-dims", o.pagedDims, "tornado at this size, paged (0: skip)")->capture_default_str();
    app.add_option("--paged-budget", o.pagedBudget, "--vram-budget MiB of the paged case")->capture_default_str();
    app.add_option("--host-cache", o.hostCache, "--host-cache MiB (decoded bricks kept on the host)")->capture_default_str();
    app.add_option("--paged-container", o.pagedContainer,
                   "render this container paged instead of converting tornado (e.g. one made by `pvcast convert tornado "
                   "--dims 512 512 512`)");
    app.add_option("--viewer", o.viewer, "the pvcast binary: also run `pvcast view` under xvfb-run");
    CLI11_PARSE(app, argc, argv);
    try {
        const fs::path dir = fs::temp_directory_path() / ("pvcast-bench-viewer-" + std::to_string(::getpid()));
        fs::create_directories(dir);
        std::vector<Case> cases;
        for (const std::string& d : o.datasets) {
            Case c{d + " " + std::to_string(o.dims) + "^3", {}};
            c.in.input = d;
            c.in.dims = {o.dims, o.dims, o.dims};
            cases.push_back(c);
        }
        json skipped = json::array();
        if (!o.cylinder.empty() && fs::exists(o.cylinder)) cases.push_back({"cylinder", [&] {
                                                                                  pv::InputOptions in;
                                                                                  in.input = o.cylinder;
                                                                                  return in;
                                                                              }()});
        else skipped.push_back("cylinder: no container given (--cylinder; ./run dataset cylinder makes one)");
        for (const std::string& spec : o.containers) {
            const std::size_t eq = spec.find('=');
            if (eq == std::string::npos || eq == 0) throw std::runtime_error("--container wants NAME=FILE, got '" + spec + "'");
            Case c{spec.substr(0, eq), {}};
            c.in.input = spec.substr(eq + 1);
            cases.push_back(c);
        }
        if (!o.pagedContainer.empty()) {
            Case c{std::filesystem::path(o.pagedContainer).stem().string() + " paged", {}, o.pagedBudget};
            c.in.input = o.pagedContainer;
            cases.push_back(c);
        } else if (o.pagedDims > 0) {
            const std::string path = (dir / "tornado-paged.pvb").string();
            const int n = o.pagedDims;
            auto t = Clock::now();
            pv::convertToPvb([&] { return pv::openGenerator("tornado", {n, n, n}, 0.0); }, path, pv::ConvertOptions{});
            std::fprintf(stderr, "converted tornado %d^3 in %.1f s\n", n, since(t));
            Case c{"tornado " + std::to_string(n) + "^3 paged", {}, o.pagedBudget};
            c.in.input = path;
            cases.push_back(c);
        }
        json rows = json::array();
        std::string device = "none", driver = "none";
        for (const Case& c : cases) {
            json row;
            row["case"] = c.name;
            row["vram_budget_mib"] = c.budget;
            row["host_cache_mib"] = o.hostCache;
            row["load_before"] = loadAverage();
            row["frame_api"] = measureFrames(o, c, device, driver);
            if (!o.viewer.empty()) row["viewer"] = measureViewer(o, c, dir);
            row["load_after"] = loadAverage();
            rows.push_back(row);
        }
        fs::remove_all(dir);
        json out;
        out["benchmark"] = "viewer";
        out["machine"] = o.backend == "vulkan" ? pvbench::machineJson(device, driver) : pvbench::machineJson();
        const char* lp = std::getenv("LP_NUM_THREADS");
        out["settings"] = {{"size", o.size}, {"dims", o.dims}, {"backend", o.backend}, {"device", o.device},
                           {"coarse_stride", o.coarse}, {"passes", pv::refinementPasses(o.coarse).size()},
                           {"orbit", std::to_string(o.orbitFrames) + " frames over " + std::to_string(o.orbitDegrees) + " degrees"},
                           {"repeat", o.repeat}, {"view", "far"},
                           {"lavapipe_threads", lp ? std::string(lp) : "LP_NUM_THREADS unset: one per core"},
                           {"interaction_frame", "frame API: the coarse pass and the preview fill; viewer: poll to present"}};
        out["skipped"] = skipped;
        out["rows"] = rows;
        std::cout << out.dump(2) << std::endl;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pvcast-bench-viewer: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
