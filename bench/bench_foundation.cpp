// Foundation benchmark: mask, extraction and CPU render (filter on vs off) per data set, as JSON on stdout.
#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <cstring>
#include <string>
#include <vector>

#include "bench_common.h"
#include "core/dense_source.h"
#include "core/extract.h"
#include "core/generators.h"
#include "core/mask.h"
#include "machine_info.h"
#include "render/cpu_renderer.h"
#include "render/render_options.h"

namespace {

struct Args {
    std::vector<std::string> datasets{"stuart"};
    int dims = 128;
    int size = 512;
    int repeat = 3;
};

Args parse(int argc, char** argv) {
    Args a;
    pvbench::forEachOption(argc, argv, [&](const std::string& s, const std::function<std::string()>& next) {
        if (s == "--dataset") a.datasets = {next()};
        else if (s == "--all") {
            a.datasets.clear();
            for (const auto& g : pv::generators()) a.datasets.push_back(g.name);
        } else if (s == "--dims") a.dims = std::stoi(next());
        else if (s == "--size") a.size = std::stoi(next());
        else if (s == "--repeat") a.repeat = std::stoi(next());
        else if (s == "--help" || s == "-h") {
            std::printf("usage: pvcast-bench-foundation [--dataset NAME | --all] [--dims N] [--size PIXELS] [--repeat K]\n");
            std::exit(0);
        } else throw std::runtime_error("unknown option " + s);
    });
    return a;
}

pvbench::Timing timing(const Args& a) { return pvbench::Timing{a.repeat, 1e30, 1.0}; }

std::string benchOne(const std::string& name, const Args& a) {
    pv::FieldSet fs = pv::deriveFields(pv::generate(name, {a.dims, a.dims, a.dims}), pv::WChoice::parse("a"));
    pv::RenderOptions o;
    o.width = o.height = a.size;
    double radius = pv::tubeRadius(o, fs.v.lattice);
    pv::PvMask mask;
    double maskS = pvbench::medianSeconds(a.repeat, [&] { mask = pv::computeMask(fs, radius); });
    pv::ExtractResult lines;
    double extractS = pvbench::medianSeconds(a.repeat, [&] { lines = pv::extractLines(fs, pv::computeFaceFlags(fs)); });
    pv::DenseSource src(fs, &mask);
    // Side by side in one run, interleaved, so machine noise hits both alike; each one's fastest frame.
    pvbench::Backend b = pvbench::cpuBackend("cpu-dense", src, src.grid(), pv::makeRenderParams(o, fs));
    const std::vector<pvbench::Config> cs = pvbench::timeSkips(b, b.base, {pvk::PV_SKIP_HDDA, pvk::PV_SKIP_NONE}, timing(a));
    const pv::RenderStats &on = cs[0].last.stats, &off = cs[1].last.stats;
    double sOn = cs[0].best(), sOff = cs[1].best();
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  "{\"dataset\": \"%s\", \"dims\": [%d, %d, %d], \"mask_seconds\": %.4f, \"active_fraction\": %.5f, "
                  "\"raw_fraction\": %.5f, \"extract_seconds\": %.4f, \"lines\": %zu, \"render_size\": [%d, %d], "
                  "\"render_filter_on_seconds\": %.4f, \"render_filter_off_seconds\": %.4f, \"filter_speedup\": %.2f, "
                  "\"seeds_on\": %llu, \"hits_on\": %llu, \"seeds_off\": %llu, \"samples\": %llu}",
                  name.c_str(), a.dims, a.dims, a.dims, maskS, mask.activeFraction, mask.rawFraction, extractS,
                  lines.lines.size(), a.size, a.size, sOn, sOff, sOff / sOn, (unsigned long long)on.seeds,
                  (unsigned long long)on.hits, (unsigned long long)off.seeds, (unsigned long long)on.samples);
    return buf;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        Args a = parse(argc, argv);
        std::printf("{\"benchmark\": \"foundation\", \"machine\": %s, \"repeat\": %d, \"timing\": \"%s\", \"w\": \"a\", "
                    "\"newton_iterations\": 10, \"step_voxels\": 0.5, \"results\": [\n",
                    pvbench::machineJson().c_str(), a.repeat, timing(a).describe().c_str());
        for (std::size_t i = 0; i < a.datasets.size(); ++i) {
            std::printf("  %s%s\n", benchOne(a.datasets[i], a).c_str(), i + 1 < a.datasets.size() ? "," : "");
            std::fflush(stdout);
        }
        std::printf("]}\n");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pvcast-bench-foundation: error: %s\n", e.what());
        return 1;
    }
}
