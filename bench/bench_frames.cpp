// Frame API benchmark: the first and second frame of one session against a fresh session's frame, per backend
// and residency (in-core, paged), as JSON: what a front end that keeps its FrameRenderer saves per frame.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "container/pvb_file.h"
#include "converter/convert.h"
#include "converter/generator_reader.h"
#include "bench_options.h"
#include "core/clock.h"
#include "machine_info.h"
#include "render/frame_renderer.h"

namespace fs = std::filesystem;
using json = pvbench::Json;

namespace {

using pv::Clock;
using pv::since;

using Options = pvbench::FramesOptions;

// The far view, then the same view with new parameters: what a user changes between frames in the viewer.
pv::RenderOptions farView(const Options& o) {
    pv::RenderOptions r;
    r.width = r.height = o.size;
    return r;
}
pv::RenderOptions newParameters(const Options& o, double radius) {
    pv::RenderOptions r = farView(o);
    r.radius = 0.7 * radius;
    r.minSwirl = 0.2;
    r.iterations = 8;
    r.skip = pvk::PV_SKIP_MASK;
    return r;
}

json frameJson(double wall, const pv::Frame& f) {
    json j;
    j["wall_seconds"] = wall;
    j["prepare_seconds"] = f.stats.prepareSeconds;
    j["ray_seconds"] = f.stats.work.seconds;
    j["bricks_loaded"] = f.stats.paging.loaded;
    j["passes"] = f.stats.paging.passes;
    return j;
}

// One session: construct, frame 1 (far view), frame 2 (new parameters); then a fresh session's frame 2.
json measure(const Options& o, const std::shared_ptr<const pv::PvbFile>& file, const std::string& backend, double budgetMiB,
             std::string& device, std::string& driver) {
    pv::Scene scene;
    scene.container = file;
    pv::RendererOptions ro;
    ro.backend = backend;
    ro.device = o.device;
    ro.vramBudgetMiB = budgetMiB;
    auto t = Clock::now();
    pv::FrameRenderer session(scene, ro);
    const double build = since(t);
    device = session.deviceName();
    driver = session.driverName();
    t = Clock::now();
    const pv::Frame f1 = session.render(farView(o));
    const double w1 = since(t);
    const pv::RenderOptions c = newParameters(o, file->info().radius);
    t = Clock::now();
    const pv::Frame f2 = session.render(c);
    const double w2 = since(t);
    t = Clock::now();
    pv::FrameRenderer fresh(scene, ro);
    const pv::Frame g2 = fresh.render(c);
    const double wf = since(t);
    json j;
    j["backend"] = backend;
    j["paged"] = f1.stats.paging.paged;
    j["pool_slots"] = f1.stats.plan.slots;
    j["leaves"] = file->leafCount();
    j["construct_seconds"] = build;
    j["first_frame"] = frameJson(w1, f1);
    j["second_frame"] = frameJson(w2, f2);
    j["fresh_session_second_frame"] = frameJson(wf, g2);
    j["fresh_over_second"] = wf / w2;
    j["images_identical"] = f2.image.rgba == g2.image.rgba && f2.image.cls == g2.image.cls;
    std::fprintf(stderr, "%-6s %-7s first %.3f s (prepare %.3f), second %.3f s (prepare %.3f), fresh %.3f s: %.2fx\n",
                 backend.c_str(), f1.stats.paging.paged ? "paged" : "in-core", w1, f1.stats.prepareSeconds, w2,
                 f2.stats.prepareSeconds, wf, wf / w2);
    return j;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    if (int rc = 0; !pvbench::commandLine(argc, argv, o, rc)) return rc;
    try {
        const fs::path dir = fs::temp_directory_path() / ("pvcast-bench-frames-" + std::to_string(::getpid()));
        fs::create_directories(dir);
        const std::string path = (dir / (o.dataset + ".pvb")).string();
        pv::convertToPvb([&] { return pv::openGenerator(o.dataset, {o.dims, o.dims, o.dims}, 0.0); }, path, pv::ConvertOptions{});
        auto file = std::make_shared<const pv::PvbFile>(path);
        fs::remove_all(dir);  // the open descriptor keeps the container readable
        const double brickMiB = double(pv::kBrickFloats * sizeof(float) + 4) / double(1 << 20);
        const double overheadMiB =
            double(pv::frameOverheadBytes(file->leafCount(), file->header().maskSize, o.size, o.size)) / double(1 << 20);
        const double pagedBudget = overheadMiB + o.pagedFraction * double(file->leafCount()) * brickMiB;
        json rows = json::array();
        std::string vkDevice = "none", vkDriver = "none";
        for (const std::string& b : o.backends)
            for (double budget : {0.0, pagedBudget}) {
                std::string device, driver;
                json row = measure(o, file, b, budget, device, driver);
                row["vram_budget_mib"] = budget;
                rows.push_back(row);
                if (b == "vulkan") vkDevice = device, vkDriver = driver;
            }
        json out;
        out["benchmark"] = "frames";
        out["machine"] = pvbench::machineJson(vkDevice, vkDriver);
        out["settings"] = {{"dataset", o.dataset}, {"dims", o.dims}, {"size", o.size}, {"paged_fraction", o.pagedFraction},
                           {"first_frame", "far view, defaults"},
                           {"second_frame", "far view, radius 0.7x, min swirl 0.2, 8 iterations, skip mask"}};
        out["rows"] = rows;
        std::printf("%s\n", out.dump(2, ' ', false, json::error_handler_t::replace).c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pvcast-bench-frames: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
