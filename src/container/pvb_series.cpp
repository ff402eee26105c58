// The series index: written as JSON after an 8-byte magic, read back with every field checked.
#include "container/pvb_series.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/files.h"
#include "core/json.h"

namespace pv {

namespace {

// A series of a million steps is an index of tens of MB; anything larger is not an index.
constexpr std::uint64_t kMaxIndexBytes = std::uint64_t(256) << 20;

Json triple(const double* a) { return Json::array({a[0], a[1], a[2]}); }

std::string readIndexText(const std::string& path) {
    InputFd fd(path);
    struct stat st {};
    if (::fstat(fd.get(), &st) != 0 || !S_ISREG(st.st_mode)) throw Error("'" + path + "' is not a regular file");
    if (std::uint64_t(st.st_size) > kMaxIndexBytes) throw Error("'" + path + "' is too large to be a series index");
    std::string text(std::size_t(st.st_size), '\0');
    std::size_t got = 0;
    while (got < text.size()) {
        const ssize_t r = ::pread(fd.get(), text.data() + got, text.size() - got, off_t(got));
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) throw Error("cannot read '" + path + "': " + (r < 0 ? std::strerror(errno) : "it shrank while read"));
        got += std::size_t(r);
    }
    return text;
}

}  // namespace

void writeSeriesIndex(const std::string& path, const SeriesIndex& index) {
    // One step per line, so the index reads (and diffs) as a table.
    const Lattice& L = index.lattice;
    Json head;
    head["format"] = "pvcast series";
    head["version"] = kSeriesVersion;
    head["dims"] = Json::array({L.dims[0], L.dims[1], L.dims[2]});
    head["origin"] = triple(L.origin.data());
    head["spacing"] = triple(L.spacing.data());
    head["w"] = index.w;
    head["provenance"] = index.provenance;
    std::string text = std::string(kSeriesMagic, 8) + "\n" + jsonText(head);
    text.pop_back();  // the closing brace: the steps follow inside the same object
    text += ",\n \"steps\": [\n";
    for (std::size_t k = 0; k < index.steps.size(); ++k)
        text += "  " + jsonText(Json{{"time", index.steps[k].time}, {"file", index.steps[k].file}}) +
                (k + 1 < index.steps.size() ? ",\n" : "\n");
    text += " ]}\n";
    writeFileAtomically(path, text);
}

bool isPvbSeries(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) return false;
    char magic[8] = {0};
    bool ok = ::pread(fd, magic, sizeof magic, 0) == ssize_t(sizeof magic) && std::memcmp(magic, kSeriesMagic, 8) == 0;
    ::close(fd);
    return ok;
}

PvbSeries::PvbSeries(const std::string& path) : path_(path) {
    const std::string bad = "'" + path + "' is not a valid series index: ";
    const std::string text = readIndexText(path);
    if (text.size() < 8 || std::memcmp(text.data(), kSeriesMagic, 8) != 0)
        throw Error("'" + path + "' is not a series index (bad magic)");
    Json j;
    try {
        j = Json::parse(text.begin() + 8, text.end());
    } catch (const std::exception& e) {
        throw Error(bad + "its JSON does not parse (" + std::string(e.what()).substr(0, 160) + ")");
    }
    try {
        if (!j.is_object()) throw Error("it is not a JSON object");
        if (j.value("version", 0) != kSeriesVersion)
            throw Error("version " + j.value("version", Json(nullptr)).dump() + "; this pvcast reads version " +
                        std::to_string(kSeriesVersion));
        Lattice& L = index_.lattice;
        for (int a = 0; a < 3; ++a) {
            L.dims[a] = j.at("dims").at(a).get<int>();
            L.origin[a] = j.at("origin").at(a).get<double>();
            L.spacing[a] = j.at("spacing").at(a).get<double>();
            if (L.dims[a] < 2 || !std::isfinite(L.origin[a]) || !(L.spacing[a] > 0 && std::isfinite(L.spacing[a])))
                throw Error("its lattice is not a grid of at least 2 nodes per axis with finite, positive spacing");
        }
        index_.w = j.at("w").get<std::string>();
        index_.provenance = j.value("provenance", std::string());
        std::vector<double> times;
        for (const Json& s : j.at("steps")) {
            SeriesStep step;
            step.time = s.at("time").get<double>();
            step.file = s.at("file").get<std::string>();
            if (step.file.empty()) throw Error("step " + std::to_string(times.size()) + " names no file");
            times.push_back(step.time);
            index_.steps.push_back(step);
        }
        axis_ = TimeAxis(times, "'" + path + "'");
    } catch (const Error& e) {
        throw Error(bad + e.what());
    } catch (const std::exception& e) {  // nlohmann: a missing key or a value of the wrong type
        throw Error(bad + std::string(e.what()).substr(0, 160));
    }
    dir_ = std::filesystem::path(path).parent_path().string();
}

std::string PvbSeries::stepPath(std::size_t k) const {
    const std::filesystem::path f(index_.steps.at(k).file);
    return f.is_absolute() || dir_.empty() ? f.string() : (std::filesystem::path(dir_) / f).string();
}

std::shared_ptr<const PvbFile> PvbSeries::openStep(std::size_t k) const {
    const std::string p = stepPath(k);
    auto file = std::make_shared<const PvbFile>(p);
    if (!file->info().lattice.sameAs(index_.lattice))
        throw Error("step " + std::to_string(k) + " ('" + p + "') of series '" + path_ + "' is not on the series' lattice");
    return file;
}

}  // namespace pv
