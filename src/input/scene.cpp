// The scene behind `pvcast render` and every other front end: readers and the converter wired into the frame API.
#include "input/scene.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>

#include "container/pvb_file.h"
#include "core/error.h"
#include "core/generators.h"

namespace pv {

bool isContainerInput(const InputOptions& in) { return !findGenerator(in.input) && isPvbFile(in.input); }

ConvertOptions convertOptions(const InputOptions& in, double radius) {
    ConvertOptions o;
    o.w = WChoice::parse(in.w);
    if (o.w.kind == WChoice::File) {
        InputOptions win = in;
        win.input = o.w.path;
        win.maskArray.clear();  // the mask belongs to v
        o.openW = inputFactory(win, false);
    }
    o.radius = radius;
    o.nanAsSolid = in.nanAsSolid;
    o.provenance = "input: " + in.input + "\n";
    return o;
}

namespace {

// The device renders bricks, so a dense input becomes a container in the temp folder. It is unlinked as soon as it
// is open: the descriptor keeps its bytes readable, and nothing is left behind however the process ends later.
std::shared_ptr<const PvbFile> temporaryContainer(const ReaderFactory& open, ConvertOptions o, double minStrength,
                                                  bool progress) {
    static std::atomic<int> serial{0};
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("pvcast-render-" + std::to_string(::getpid()) + "-" + std::to_string(serial++) + ".pvb"))
                                 .string();
    o.progress = progress;
    // The frame's criterion: its hysteresis groups the whole field's cells, which the kernel cannot do per cell.
    o.minStrength = minStrength;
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

}  // namespace

Scene openScene(const InputOptions& in, bool timeSeries, bool progress) {
    Scene s;
    if (isContainerInput(in)) {
        s.container = std::make_shared<const PvbFile>(in.input);
        return s;
    }
    ReaderFactory open = inputFactory(in, timeSeries);
    s.lattice = open()->lattice();
    s.fields = [in, timeSeries] { return std::make_shared<const FieldSet>(loadFields(in, timeSeries)); };
    s.convert = [open, in, progress](double radius, double minStrength) {
        return temporaryContainer(open, convertOptions(in, radius), minStrength, progress);
    };
    return s;
}

Scene readerScene(ReaderFactory open, const std::string& name, const WChoice& w, ReaderFactory openW, bool progress,
                  bool nanAsSolid) {
    if (w.kind == WChoice::File && !openW) throw Error("w file '" + w.path + "' has no reader");
    Scene s;
    s.lattice = open()->lattice();
    s.fields = [open, name, w, openW, nanAsSolid] {
        auto v = open();
        auto user = w.kind == WChoice::File ? openW() : nullptr;
        return std::make_shared<const FieldSet>(loadFields(*v, name, w, user.get(), nanAsSolid));
    };
    s.convert = [open, name, w, openW, progress, nanAsSolid](double radius, double minStrength) {
        ConvertOptions o;
        o.w = w;
        o.nanAsSolid = nanAsSolid;
        o.openW = openW;
        o.radius = radius;
        o.provenance = "input: " + name + "\n";
        return temporaryContainer(open, o, minStrength, progress);
    };
    return s;
}

}  // namespace pv
