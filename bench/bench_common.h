// Shared pieces of the benchmarks that render: views, backends, frame timing, image comparison, Vulkan hooks.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_json.h"
#include "bench_options.h"
#include "container/pvb_file.h"
#include "core/fields.h"
#include "core/generators.h"
#include "core/mask.h"
#include "machine_info.h"
#include "render/frame_renderer.h"
#include "render/render_options.h"
#include "render/vk_context.h"

namespace pvbench {

// ---- views ------------------------------------------------------------------------------------------------------

inline pv::Vec3d domainLo(const pv::Lattice& L) { return L.origin; }
inline pv::Vec3d domainHi(const pv::Lattice& L) { return L.upper(); }

// The paper's two views: the default far view that frames the whole domain, and a close-up from inside the
// bounding box (30% along the diagonal) looking at the centre, where most rays start inside the data.
struct View {
    std::string name;
    pv::CameraSpec camera;
};
inline std::vector<View> paperViews(const pv::Lattice& L) {
    View far{"far", {}};
    View close{"close-up", pv::closeUpCamera(domainLo(L), domainHi(L))};
    return {far, close};
}
inline Json cameraJson(const pv::CameraSpec& c) {
    Json o;
    o["position"] = c.position ? vec3(*c.position) : Json("default far view");
    o["target"] = c.target ? vec3(*c.target) : Json("domain centre");
    o["fov_deg"] = num(c.fovDeg);
    return o;
}

using pv::skipName;

// ---- frames -----------------------------------------------------------------------------------------------------

struct Frame {
    pv::Image image;
    pv::RenderStats stats;  // the ray casting only: data preparation happens in the warm-up frame
};

// A non-owning handle, for data a benchmark keeps on its stack while renderers use it.
template <class T>
std::shared_ptr<const T> borrowed(const T& x) {
    return std::shared_ptr<const T>(std::shared_ptr<const T>(), &x);
}

// One way to render: the frame API over dense fields or a container, on one backend. `base` holds the frame's
// size, radius and knobs; each run sets its camera and skip mode.
struct Backend {
    std::string name;
    pv::RenderOptions base;
    std::shared_ptr<pv::FrameRenderer> renderer;
    std::function<Frame(const pv::RenderOptions&)> render;  // renderer's frames (a test may script its own)
};

inline Backend frameBackend(const std::string& name, const pv::Scene& s, const std::string& backend,
                            const pv::RenderOptions& base) {
    pv::RendererOptions ro;
    ro.backend = backend;
    auto r = std::make_shared<pv::FrameRenderer>(s, ro);
    return Backend{name, base, r, [r](const pv::RenderOptions& o) {
                       pv::Frame f = r->render(o);
                       return Frame{std::move(f.image), f.stats.work};
                   }};
}

inline Backend denseBackend(const std::string& name, std::shared_ptr<const pv::FieldSet> fs, const pv::RenderOptions& base) {
    pv::Scene s;
    s.lattice = fs->v.lattice;
    s.fields = [fs] { return fs; };
    return frameBackend(name, s, "cpu", base);
}

inline Backend containerBackend(const std::string& name, std::shared_ptr<const pv::PvbFile> file, const std::string& backend,
                                const pv::RenderOptions& base) {
    pv::Scene s;
    s.container = std::move(file);
    return frameBackend(name, s, backend, base);
}

// A 32x32 frame outside the timings: the mask, decoding, upload, thread pools and pipeline compilation happen
// here. Returns that frame's stats: its prepareSeconds is what making the data resident took (the mask, for dense
// fields), its activeFraction the mask's.
inline pv::FrameStats warm(Backend& b) {
    pv::RenderOptions o = b.base;
    o.width = o.height = 32;
    return b.renderer->render(o).stats;
}

inline double median(std::vector<double> v) {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Per-pixel comparison of two frames of one size: mean |RGB difference| (0..255) and how many pixels changed line class.
struct ImageDiff {
    double meanAbs = 0;          // over all pixels and the three colour channels, in 8-bit units
    double classDiff = 0;        // fraction of all pixels whose class differs
    double classDiffOfLines = 0; // ... of the pixels that show a line in either frame
    bool identical = false;      // RGBA and class byte for byte
};
inline ImageDiff compareImages(const pv::Image& a, const pv::Image& b) {
    if (a.width != b.width || a.height != b.height) throw std::runtime_error("compareImages: sizes differ");
    ImageDiff d;
    std::size_t n = std::size_t(a.width) * a.height, diff = 0, lines = 0;
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) sum += std::abs(int(a.rgba[4 * i + c]) - int(b.rgba[4 * i + c]));
        bool line = a.cls[i] != pvk::PV_CLASS_NONE || b.cls[i] != pvk::PV_CLASS_NONE;
        lines += line;
        diff += a.cls[i] != b.cls[i];
    }
    d.meanAbs = sum / (3.0 * double(n));
    d.classDiff = double(diff) / double(n);
    d.classDiffOfLines = lines ? double(diff) / double(lines) : 0.0;
    d.identical = a.rgba == b.rgba && a.cls == b.cls;
    return d;
}

inline double linePixelFraction(const pv::Image& a) {
    std::size_t n = 0;
    for (auto c : a.cls) n += c != pvk::PV_CLASS_NONE;
    return a.cls.empty() ? 0.0 : double(n) / double(a.cls.size());
}

inline Json statsJson(const pv::RenderStats& s) {
    Json o;
    o["samples"] = s.samples;
    o["seeds"] = s.seeds;
    o["hits"] = s.hits;
    // Work efficiency: the share of Newton descents that ended on a visible tube (1.0 = no wasted descents).
    o["work_efficiency"] = num(s.seeds ? double(s.hits) / double(s.seeds) : NAN);
    return o;
}

// ---- Vulkan -----------------------------------------------------------------------------------------------------

// Device list for the JSON, whatever the renderer's state: it tells a reader which driver the Vulkan columns mean.
inline Json vulkanDevicesJson(std::string* firstName = nullptr, std::string* firstDriver = nullptr) {
    try {
        Json items = Json::array();
        for (const auto& d : pv::VulkanContext::listDevices()) {
            items.push_back(d.describe());
            if (firstName && firstName->empty() && d.unusable.empty()) {
                *firstName = d.name;
                if (firstDriver) *firstDriver = d.driverName + " " + d.driverInfo;
            }
        }
        return items;
    } catch (const std::exception& e) {
        return Json::array({std::string("no Vulkan: ") + e.what()});
    }
}

// Whether the Vulkan columns run, and on what: the benchmarks' Vulkan backends are frame API renderers over
// containers (the device renders bricks), made per data set by backend().
class VulkanBench {
public:
    explicit VulkanBench(bool wanted) {
        if (!wanted) {
            why_ = "disabled by --no-vulkan";
            return;
        }
        std::string reason;
        if (pv::vulkanAvailable(&reason)) available_ = true;
        else why_ = "no usable Vulkan device: " + reason;
    }
    bool available() const { return available_; }
    const std::string& why() const { return why_; }
    const std::string& device() const { return device_; }
    const std::string& driver() const { return driver_; }

    Backend backend(const std::string& name, std::shared_ptr<const pv::PvbFile> file, const pv::RenderOptions& base) {
        Backend b = containerBackend(name, std::move(file), "vulkan", base);
        device_ = b.renderer->deviceName();
        driver_ = b.renderer->driverName();
        return b;
    }
    Json json() const {
        Json o;
        o["available"] = available();
        if (!available()) o["why"] = why_;
        o["device"] = device_;
        o["driver"] = driver_;
        o["devices"] = vulkanDevicesJson();
        return o;
    }

private:
    bool available_ = false;
    std::string why_, device_, driver_;
};

// The machine block with the Vulkan device the columns ran on (or the first usable one when the renderer did not start).
inline Json machineJsonWithVulkan(const VulkanBench& vk) {
    std::string name = vk.device(), driver = vk.driver();
    if (name.empty()) vulkanDevicesJson(&name, &driver);
    return machineJson(name.empty() ? "none" : name, driver.empty() ? "none" : driver);
}

// Timing of several (backend, skip) frames, run interleaved round-robin so drift and noise hit every configuration
// alike; the last frame of each configuration is kept for image comparisons.
struct Config {
    Backend* backend;
    int skip;
    std::vector<double> seconds;
    Frame last;
    double best() const { return seconds.empty() ? NAN : *std::min_element(seconds.begin(), seconds.end()); }
};
inline void runInterleaved(std::vector<Config>& configs, const std::function<pv::RenderOptions(const Config&)>& params,
                           const Timing& t) {
    const int rounds = std::max(t.repeat, t.maxRepeat);
    for (int r = 0; r < rounds; ++r) {
        bool any = false;
        for (auto& c : configs) {
            if (r > 0) {
                if (c.seconds.front() > t.longSeconds) continue;
                double total = 0;
                for (double x : c.seconds) total += x;
                if (r >= t.repeat && total >= t.minSeconds) continue;
            }
            any = true;
            c.last = c.backend->render(params(c));
            c.seconds.push_back(c.last.stats.seconds);
        }
        if (!any) break;
    }
}

// Times the given skip modes of one backend on the same parameters, interleaved; the configs in that order.
inline std::vector<Config> timeSkips(Backend& b, const pv::RenderOptions& base, const std::vector<int>& skips,
                                     const Timing& t) {
    std::vector<Config> cs;
    for (int s : skips) cs.push_back({&b, s, {}, {}});
    runInterleaved(
        cs,
        [&](const Config& c) {
            pv::RenderOptions o = base;
            o.skip = c.skip;
            return o;
        },
        t);
    return cs;
}

// Memory a dense field set of n^3 nodes needs while it is derived (v, J, w, context, mask and slack), in bytes.
inline double denseBytesNeeded(const pv::Dims& d) { return double(d[0]) * d[1] * d[2] * 4.0 * 24.0; }
inline double memAvailableBytes() {
    std::FILE* f = std::fopen("/proc/meminfo", "r");
    if (!f) return 1e18;
    char line[256];
    double kb = 1e15;
    while (std::fgets(line, sizeof line, f))
        if (std::sscanf(line, "MemAvailable: %lf kB", &kb) == 1) break;
    std::fclose(f);
    return kb * 1024.0;
}

}  // namespace pvbench
