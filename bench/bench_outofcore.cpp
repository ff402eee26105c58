// Out-of-core benchmark: tornado containers rendered in-core and through brick pools of fixed size (the budget
// passed to pvcast is the pool plus the frame's other buffers), each frame in its own pvcast process so its peak
// RSS is its own; time ratios, passes, reload factor and image identity as JSON.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_options.h"
#include "container/pvb_file.h"
#include "core/clock.h"
#include "machine_info.h"
#include "render/memory_budget.h"

namespace fs = std::filesystem;

namespace {

struct Child {
    double seconds = 0, peakRssMiB = 0;
};

// Runs argv with stdout to /dev/null (stderr passes through, so a failing pvcast's one error line shows); the wall
// time and the child's own peak RSS (wait4).
Child run(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    auto start = pv::Clock::now();
    pid_t pid = fork();
    if (pid == 0) {
        std::freopen("/dev/null", "w", stdout);
        execv(argv[0], argv.data());
        _exit(127);
    }
    int status = 0;
    struct rusage ru {};
    wait4(pid, &status, 0, &ru);
    Child c;
    c.seconds = pv::since(start);
    c.peakRssMiB = double(ru.ru_maxrss) / 1024.0;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::string cmd;
        for (const auto& a : args) cmd += a + " ";
        throw std::runtime_error("failed: " + cmd);
    }
    return c;
}

std::string slurp(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

std::string pvcastPath() {
    return (fs::read_symlink("/proc/self/exe").parent_path() / "pvcast").string();
}

}  // namespace

int main(int argc, char** argv) {
    pvbench::OutOfCoreOptions o;
    if (int rc = 0; !pvbench::commandLine(argc, argv, o, rc)) return rc;
    try {
        const int width = o.width, height = o.height;
        const std::string& backend = o.backend;
        const std::string& dir = o.dir;
        std::string device, driver;
        const std::string pvcast = pvcastPath();
        pvbench::Json rows = pvbench::Json::array();
        for (int n : o.sizes) {
            const std::string pvb = (fs::path(dir) / ("pvcast-ooc-tornado-" + std::to_string(n) + ".pvb")).string();
            Child conv;
            if (!o.keep || !fs::exists(pvb))
                conv = run({pvcast, "convert", "tornado", "--dims", std::to_string(n), std::to_string(n), std::to_string(n), "-q", "-o", pvb});
            const double payloadMiB = double(fs::file_size(pvb)) / (1 << 20);
            std::fprintf(stderr, "tornado %d^3: %.1f MiB container (converted in %.1f s, peak RSS %.0f MiB)\n", n, payloadMiB,
                         conv.seconds, conv.peakRssMiB);
            std::string ref;
            double inCoreSeconds = 0;
            std::uint64_t overhead;
            {
                pv::PvbFile f(pvb);
                overhead = pv::frameOverheadBytes(f.leafCount(), f.header().maskSize, width, height);
            }
            std::vector<double> configs = {0};
            configs.insert(configs.end(), o.pools.begin(), o.pools.end());
            for (double pool : configs) {
                const double budget = pool > 0 ? pool + double(overhead) / (1 << 20) : 0;
                const std::string png = (fs::path(dir) / "pvcast-ooc.png").string(), js = (fs::path(dir) / "pvcast-ooc.json").string();
                std::vector<std::string> args = {pvcast, "render", pvb, "--backend", backend, "--width", std::to_string(width),
                                                 "--height", std::to_string(height), "-q", "--stats-json", js, "-o", png};
                if (budget > 0) {
                    args.push_back("--vram-budget");
                    args.push_back(std::to_string(budget));
                }
                Child r = run(args);
                const pvbench::Json stats = pvbench::Json::parse(slurp(js)), &paging = stats.at("paging");
                const std::string image = slurp(png);
                device = stats.at("device").get<std::string>();
                driver = stats.at("driver").get<std::string>();
                if (budget == 0) {
                    ref = image;
                    inCoreSeconds = r.seconds;
                }
                using pvbench::num;
                pvbench::Json row;
                row["dims"] = n;
                row["pool_mib"] = pool > 0 ? num(pool, "%.6f") : nullptr;
                row["budget_mib"] = budget > 0 ? num(budget, "%.6f") : nullptr;
                row["paged"] = paging.at("paged");
                row["seconds"] = num(r.seconds, "%.3f");
                row["frame_seconds"] = num(stats.at("seconds").get<double>(), "%.3f");
                row["ratio_to_in_core"] = num(r.seconds / inCoreSeconds, "%.3f");
                row["passes"] = paging.at("passes");
                row["bricks"] = paging.at("leaves");
                row["slots"] = paging.at("slots");
                row["bricks_loaded"] = paging.at("bricks_loaded");
                row["reload_factor"] = num(paging.at("reload_factor").get<double>(), "%.3f");
                row["decode_seconds"] = num(paging.at("decode_seconds").get<double>(), "%.3f");
                row["peak_rss_mib"] = num(r.peakRssMiB, "%.1f");
                row["container_mib"] = num(payloadMiB, "%.1f");
                row["identical_to_in_core"] = image == ref;
                std::fprintf(stderr, "  %s\n", pv::jsonText(row).c_str());
                rows.push_back(row);
                fs::remove(png);
                fs::remove(js);
            }
            if (!o.keep) fs::remove(pvb);
        }
        // The machine block names the device that rendered, as the CLI reported it.
        pvbench::Json result;
        result["benchmark"] = "outofcore";
        result["machine"] = backend == "vulkan" ? pvbench::machineJson(device, driver) : pvbench::machineJson();
        result["backend"] = backend;
        result["width"] = width;
        result["height"] = height;
        result["data_set"] = "tornado";
        result["view"] = "far";
        result["skip"] = "hdda";
        result["runs"] = rows;
        const std::string json = pv::jsonText(result) + "\n";
        if (o.json.empty()) std::fputs(json.c_str(), stdout);
        else std::ofstream(o.json) << json;
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pvcast-bench-outofcore: %s\n", e.what());
        return 1;
    }
}
