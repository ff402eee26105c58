// Series conversion: frames checked up front, then one container per step (resumable), then the index.
#include "converter/series_convert.h"

#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <set>

#include "container/pvb_file.h"
#include "container/pvb_series.h"
#include "converter/text_parse.h"
#include "converter/time_derivative.h"
#include "core/error.h"

namespace pv {

namespace {

using text::numberText;

std::string stemOf(const std::string& indexPath) {
    std::filesystem::path p(indexPath);
    return p.extension() == ".pvb" ? p.stem().string() : p.filename().string();
}

// FNV-1a: a stable fingerprint of a step's sources, written into its container and compared on resume.
std::uint64_t fnv(const std::string& s, std::uint64_t h = 1469598103934665603ull) {
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    return h;
}

std::string fileStamp(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return path + " (missing)";
    return path + " " + std::to_string(st.st_size) + " " + std::to_string(st.st_mtim.tv_sec) + "." +
           std::to_string(st.st_mtim.tv_nsec);
}

std::string sourceKey(const SeriesFrames& f, const ReaderOptions& ro, const ConvertOptions& o, std::size_t k) {
    std::string s = "v " + fileStamp(f.paths[k]) + " t " + numberText(f.axis.times()[k]);
    if (o.w.kind == WChoice::Material || (o.stepPair && o.stepPairReadsNeighbours)) {
        const TimeStencil st = timeDerivativeStencil(f.axis, k);
        for (int a = 0; a < st.count; ++a)
            s += "\ndt " + fileStamp(f.paths[st.step[a]]) + " t " + numberText(f.axis.times()[st.step[a]]);
    }
    s += "\nw " + (o.stepPair ? o.stepPairName : o.w.name()) + " radius " + numberText(o.radius) + " strength " + numberText(o.minStrength) + " nan " +
         std::to_string(o.nanToZero) + " zstd " + std::to_string(o.zstdLevel) + " array " + ro.array + " grid " + ro.grid;
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv(s)));
    return hex;
}

// The "key: value" a container's provenance holds for `key`, or "".
std::string provenanceValue(const std::string& prov, const std::string& key) {
    const std::string k = key + ": ";
    std::size_t at = prov.rfind("\n" + k);
    if (prov.compare(0, k.size(), k) == 0) at = 0;
    else if (at == std::string::npos) return "";
    else ++at;
    const std::size_t end = prov.find('\n', at);
    return prov.substr(at + k.size(), end == std::string::npos ? std::string::npos : end - at - k.size());
}

bool reusable(const std::string& path, const std::string& key) {
    if (!std::filesystem::exists(path)) return false;
    try {
        PvbFile f(path);
        return provenanceValue(f.info().provenance, "series-key") == key;
    } catch (const Error&) {
        return false;  // damaged or foreign: converted again
    }
}

}  // namespace

SeriesFrames seriesFrames(const std::string& globOrList, const ReaderOptions& ro, bool dtGiven) {
    SeriesFrames f;
    f.paths = expandFrameList(globOrList);
    if (f.paths.size() > std::size_t(1) << 24) throw Error("a series of " + std::to_string(f.paths.size()) + " frames is too long");
    if (!(std::isfinite(ro.dt) && ro.dt > 0)) throw Error("--dt must be positive and finite, got " + numberText(ro.dt));
    std::vector<double> recorded;
    for (std::size_t k = 0; k < f.paths.size(); ++k) {
        auto r = openVolume(f.paths[k], ro);
        if (r->components() != 3)
            throw Error("frame '" + f.paths[k] + "' holds " + std::to_string(r->components()) +
                        " components per node; a 3D series needs velocity fields of 3");
        if (k == 0) f.lattice = r->lattice();
        else if (!r->lattice().sameAs(f.lattice))
            throw Error("frame '" + f.paths[k] + "' is not on the lattice of frame '" + f.paths[0] + "'");
        const double t = r->time();
        if (k > 0 && std::isnan(t) != std::isnan(recorded[0]))
            throw Error("frame '" + f.paths[k] + (std::isnan(t) ? "' records no time but frame '" : "' records a time but frame '") +
                        f.paths[0] + (std::isnan(t) ? "' does" : "' does not"));
        if (!std::isnan(t) && dtGiven && k > 0 && !(std::abs(t - recorded.back() - ro.dt) <= 1e-3 * ro.dt))
            throw Error("frame '" + f.paths[k] + "' is at t = " + numberText(t) + ", " + numberText(t - recorded.back()) +
                        " after the frame before it, but the time step (--dt) is " + numberText(ro.dt));
        recorded.push_back(t);
    }
    std::vector<double> times = recorded;
    if (std::isnan(recorded[0]))
        for (std::size_t k = 0; k < times.size(); ++k) times[k] = double(k) * ro.dt;
    f.axis = TimeAxis(times, "the series '" + globOrList + "'");
    return f;
}

ReaderFactory stepReader(const SeriesFrames& f, const ReaderOptions& ro, std::size_t k) {
    return [path = f.paths.at(k), ro] { return openVolume(path, ro); };
}

ReaderFactory stepTimeDerivative(const SeriesFrames& f, const ReaderOptions& ro, std::size_t k) {
    const TimeStencil st = timeDerivativeStencil(f.axis, k);
    return [st, paths = f.paths, ro, k] {
        return openTimeDerivative(st, [&](std::size_t s) { return openVolume(paths[s], ro); },
                                  "step " + std::to_string(k) + " ('" + paths[k] + "')");
    };
}

std::string seriesStepName(const std::string& indexPath, std::size_t k) {
    char name[32];
    std::snprintf(name, sizeof name, "step-%05zu.pvb", k);
    return stemOf(indexPath) + ".steps/" + name;
}

std::string seriesStepPath(const std::string& indexPath, std::size_t k) {
    const std::filesystem::path dir = std::filesystem::path(indexPath).parent_path();
    return (dir / seriesStepName(indexPath, k)).string();
}

SeriesConvertStats convertSeries(const SeriesFrames& frames, const ReaderOptions& ro, const std::string& indexPath,
                                 const ConvertOptions& opts,
                                 const std::function<void(std::size_t, const ConvertStats&, bool)>& onStep) {
    const auto start = std::chrono::steady_clock::now();
    if (opts.w.kind == WChoice::File && !opts.stepPair)
        throw Error("--w FILE names one field; a series takes w = a, b, Da or liutex (each step's own)");
    const std::size_t n = frames.paths.size();
    // A single step has no dv/dt: refused now.
    if (opts.w.kind == WChoice::Material || (opts.stepPair && opts.stepPairReadsNeighbours))
        timeDerivativeStencil(frames.axis, 0);
    const std::string wName = opts.stepPair ? opts.stepPairName : opts.w.name();
    { AtomicFile probe(indexPath); }  // fail before any work when the index cannot be written
    const std::filesystem::path stepDir = std::filesystem::path(seriesStepPath(indexPath, 0)).parent_path();
    std::error_code ec;
    std::filesystem::create_directories(stepDir, ec);
    if (ec) throw Error("cannot create '" + stepDir.string() + "': " + ec.message());

    SeriesConvertStats st;
    st.steps = n;
    SeriesIndex index;
    index.lattice = frames.lattice;
    index.w = wName;
    for (std::size_t k = 0; k < n; ++k) {
        const std::string path = seriesStepPath(indexPath, k);
        const std::string key = sourceKey(frames, ro, opts, k);
        ConvertStats cs;
        const bool reuse = reusable(path, key);
        if (!reuse) {
            ConvertOptions o = opts;
            ReaderFactory openV = stepReader(frames, ro, k);
            if (o.stepPair) o.stepPair(k, openV, o.w, o.openW);
            else if (o.w.kind == WChoice::Material) o.openW = stepTimeDerivative(frames, ro, k);
            o.provenance = opts.provenance + "frame: " + frames.paths[k] + "\nstep: " + std::to_string(k) + " of " +
                           std::to_string(n) + "\ntime: " + numberText(frames.axis.times()[k]) + "\nseries-key: " + key + "\n";
            cs = convertToPvb(openV, path, o);
            ++st.converted;
        } else {
            ++st.reused;
        }
        st.bytes += std::filesystem::file_size(path);
        index.steps.push_back({frames.axis.times()[k], seriesStepName(indexPath, k)});
        if (onStep) onStep(k, cs, reuse);
    }
    index.provenance = opts.provenance + "steps: " + std::to_string(n) + "\n" + "w: " + wName + "\npvcast: " + PV_VERSION + "\n";
    writeSeriesIndex(indexPath, index);
    // Step files of an earlier, longer series in the same folder would only take space.
    const std::regex ours("step-[0-9]{5}\\.pvb");
    std::set<std::string> named;
    for (std::size_t k = 0; k < n; ++k) named.insert(std::filesystem::path(seriesStepPath(indexPath, k)).filename().string());
    for (const auto& e : std::filesystem::directory_iterator(stepDir, ec)) {
        const std::string name = e.path().filename().string();
        if (std::regex_match(name, ours) && !named.count(name)) std::filesystem::remove(e.path(), ec);
    }
    st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return st;
}

}  // namespace pv
