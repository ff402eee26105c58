// What every benchmark prints beside its figures: host, CPU model, thread count and the date.
#pragma once
#include <tbb/info.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include "bench_json.h"
#include "core/clock.h"

namespace pvbench {

inline std::string cpuModel() {
    std::ifstream f("/proc/cpuinfo");
    std::string line;
    while (std::getline(f, line))
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    return "unknown";
}

inline std::string hostName() {
    char buf[256] = {0};
    gethostname(buf, sizeof buf - 1);
    return buf;
}

inline std::string today() {
    std::time_t t = std::time(nullptr);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%d", std::gmtime(&t));
    return buf;
}

// The machine block of the benchmark JSON.
inline Json machineJson() {
    Json m;
    m["host"] = hostName();
    m["cpu"] = cpuModel();
    m["threads"] = tbb::info::default_concurrency();
    m["device"] = "CPU (TBB)";
    m["date"] = today();
    return m;
}

// The same block for benchmarks that also time a Vulkan device: its name and driver sit beside the CPU's, so a
// reader of any single JSON file knows which lavapipe or GPU the Vulkan columns mean.
inline Json machineJson(const std::string& vulkanDevice, const std::string& vulkanDriver) {
    Json m = machineJson();
    m["vulkan_device"] = vulkanDevice;
    m["vulkan_driver"] = vulkanDriver;
    return m;
}

// Median wall time of `repeat` runs of f, in seconds.
template <class F>
double medianSeconds(int repeat, F&& f) {
    std::vector<double> t;
    for (int i = 0; i < repeat; ++i) {
        auto s = pv::Clock::now();
        f();
        t.push_back(pv::since(s));
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
}

}  // namespace pvbench
