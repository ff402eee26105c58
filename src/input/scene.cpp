// The scene behind `pvcast render` and every other front end: readers and the converter wired into the frame API.
#include "input/scene.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>

#include "container/pvb_file.h"
#include "container/pvb_series.h"
#include "core/error.h"
#include "core/generators.h"
#include "input/convert_input.h"
#include "input/pair_source.h"

namespace pv {

bool isContainerInput(const InputOptions& in) { return !findGenerator(in.input) && isPvbFile(in.input); }

bool convertedInput(const InputOptions& in) {
    return !findGenerator(in.input) && (isPvbFile(in.input) || isPvbSeries(in.input));
}

Scene reopenScene(const InputOptions& was, const InputOptions& now, bool timeSeries) {
    if (convertedInput(was)) {
        const bool radius = now.observerRadius != was.observerRadius;
        throw Error(std::string(radius ? "--observer-radius" : "--observer") +
                    " cannot change here: a container's fields were computed when it was converted; convert the "
                    "snapshots again with " + (radius ? "--observer-radius " + std::to_string(now.observerRadius)
                                                       : "--observer " + now.observer) +
                    ", or view them as they are (--series)");
    }
    return openScene(now, timeSeries, false);
}

namespace {

// The device renders bricks, so a dense input becomes a container in the temp folder. It is unlinked as soon as it
// is open: the descriptor keeps its bytes readable, and nothing is left behind however the process ends later.
std::shared_ptr<const PvbFile> temporaryContainer(const ReaderFactory& open, ConvertOptions o) {
    static std::atomic<int> serial{0};
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("pvcast-render-" + std::to_string(::getpid()) + "-" + std::to_string(serial++) + ".pvb"))
                                 .string();
    convertToPvb(open, path, o);
    std::shared_ptr<const PvbFile> file;
    try {
        file = std::make_shared<const PvbFile>(path);
    } catch (...) {
        std::filesystem::remove(path);
        throw;
    }
    std::filesystem::remove(path);
    return file;
}

// The frame's criterion is the converter's: its hysteresis groups the whole field's cells, which the kernel cannot
// do per cell.
ConvertParams deviceParams(double radius, double minStrength, bool nanAsSolid, bool progress) {
    ConvertParams p;
    p.radius = radius;
    p.minStrength = minStrength;
    p.nanAsSolid = nanAsSolid;
    p.progress = progress;
    return p;
}

}  // namespace

Scene seriesScene(std::shared_ptr<const PvbSeries> series) {
    Scene s;
    s.lattice = series->lattice();
    s.times = series->axis();
    s.step = [series](std::size_t k) {
        Scene c;
        c.container = series->openStep(k);
        return c;
    };
    return s;
}

Scene openScene(const InputOptions& in, bool timeSeries, bool progress) {
    checkObserver(in);
    Scene s;
    if (!findGenerator(in.input) && isPvbSeries(in.input)) return seriesScene(std::make_shared<const PvbSeries>(in.input));
    if (in.series) {
        if (timeSeries) throw Error("--series (3D snapshots) and --time-series (2D frames stacked in space-time) exclude each other");
        const WChoice w = WChoice::parse(in.w);
        if (w.kind == WChoice::File) throw Error("--w FILE names one field; a series takes w = a, b or Da");
        auto frames = std::make_shared<const SeriesFrames>(inputFrames(in));
        const ReaderOptions ro = readerOptions(in);
        // A single snapshot has no dv/dt.
        if (w.kind == WChoice::Material || in.observer == "optimal") timeDerivativeStencil(frames->axis, 0);
        s.lattice = frames->lattice;
        s.times = frames->axis;
        s.step = [frames, in, progress](std::size_t k) {
            const PairSource p = stepPair(in, *frames, k);
            return readerScene(p.openV, p.name, p.w, p.openW, progress, in.nanAsSolid);
        };
        return s;
    }
    if (isContainerInput(in)) {
        s.container = std::make_shared<const PvbFile>(in.input);
        return s;
    }
    if (WChoice::parse(in.w).kind == WChoice::Material)
        throw Error("w = Da needs a time series (a series container or --series snapshots): dv/dt comes from the "
                    "neighbouring steps");
    if (WChoice::parse(in.w).kind == WChoice::Liutex)
        return readerScene(inputFactory(in, timeSeries), in.input, WChoice::parse(in.w), nullptr, progress, in.nanAsSolid);
    ReaderFactory open = inputFactory(in, timeSeries);
    s.lattice = open()->lattice();
    s.fields = [in, timeSeries] { return std::make_shared<const FieldSet>(loadFields(in, timeSeries)); };
    s.convert = [open, in, progress](double radius, double minStrength) {
        return temporaryContainer(open, convertOptions(in, deviceParams(radius, minStrength, in.nanAsSolid, progress)));
    };
    return s;
}

Scene readerScene(ReaderFactory open, const std::string& name, const WChoice& w, ReaderFactory openW, bool progress,
                  bool nanAsSolid) {
    if (w.kind == WChoice::Liutex) {  // the converter streams; Liutex's pair is made from the whole field first
        const PairSource p = liutexSource(std::move(open), name);
        return readerScene(p.openV, p.name, p.w, p.openW, progress, nanAsSolid);
    }
    if (w.kind == WChoice::File && !openW) throw Error("w file '" + w.path + "' has no reader");
    if (w.kind == WChoice::Material && !openW)
        throw Error("w = Da needs a time series (a series container or --series snapshots): dv/dt comes from the "
                    "neighbouring steps");
    Scene s;
    s.lattice = open()->lattice();
    s.fields = [open, name, w, openW, nanAsSolid] {
        auto v = open();
        auto user = w.readsSecond() ? openW() : nullptr;
        return std::make_shared<const FieldSet>(loadFields(*v, name, w, user.get(), nanAsSolid));
    };
    s.convert = [open, name, w, openW, progress, nanAsSolid](double radius, double minStrength) {
        return temporaryContainer(open,
                                  convertOptions(w, openW, name, deviceParams(radius, minStrength, nanAsSolid, progress)));
    };
    return s;
}

}  // namespace pv
