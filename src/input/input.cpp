// Turns input options into readers and field sets; the single place where inputs are recognized.
#include "input/input.h"

#include <filesystem>

#include "container/pvb_series.h"
#include "converter/generator_reader.h"
#include "core/error.h"
#include "core/generators.h"
#include "input/pair_source.h"

namespace pv {

ReaderOptions readerOptions(const InputOptions& in) {
    ReaderOptions ro;
    ro.dims = in.dims;
    ro.haveDims = in.dims[0] > 0;
    ro.origin = in.origin;
    ro.spacing = in.spacing;
    ro.rawType = in.type == "f64" ? ReaderOptions::Type::Float64 : ReaderOptions::Type::Float32;
    ro.bigEndian = in.endian == "big";
    ro.components = in.components;
    ro.array = in.array;
    ro.grid = in.grid;
    ro.dt = in.dt;
    ro.maskArray = in.maskArray;
    return ro;
}

bool isSeriesInput(const InputOptions& in) { return in.series || (!findGenerator(in.input) && isPvbSeries(in.input)); }

SeriesFrames inputFrames(const InputOptions& in) {
    if (!in.series) throw Error("internal: '" + in.input + "' is not a list of series snapshots");
    return seriesFrames(in.input, readerOptions(in), in.dtGiven);
}

std::size_t selectedStep(const InputOptions& in, const TimeAxis& axis) { return in.timeGiven ? axis.nearest(in.time) : 0; }

void checkTimeAllowed(const InputOptions& in) {
    if (in.timeGiven && !in.input.empty() && !findGenerator(in.input) && !isSeriesInput(in))
        throw Error("--time picks a step of a time series (a series container, or --series snapshots) or is a data "
                    "set's time parameter; '" + in.input + "' is a single field");
}

void addInputRoles(FileRoles& roles, const InputOptions& in, bool timeSeries) {
    if (in.input.empty() || findGenerator(in.input)) return;
    if (timeSeries || in.series) {  // 2D frames, or 3D snapshots: each file is an input
        try {
            for (const std::string& f : expandFrameList(in.input)) roles.input("the input frame", f);
        } catch (const Error&) {
        }
        if (in.input[0] == '@') roles.input("the frame list", in.input.substr(1));
    } else {
        roles.input("the input", in.input);
        if (isPvbSeries(in.input)) {  // a series index: its step containers are read too
            try {
                const PvbSeries series(in.input);
                for (std::size_t k = 0; k < series.size(); ++k) roles.input("a series step", series.stepPath(k));
            } catch (const Error&) {  // a bad index says so when it is opened
            }
        }
    }
    if (!in.w.empty() && WChoice::parse(in.w).kind == WChoice::File) roles.input("the w file", in.w);
}

ReaderFactory inputFactory(const InputOptions& in, bool timeSeries) {
    if (findGenerator(in.input)) return [in] { return openGenerator(in.input, in.dims, in.time); };
    if (in.series) {
        if (timeSeries) throw Error("--series (3D snapshots) and --time-series (2D frames stacked in space-time) exclude each other");
        const SeriesFrames f = inputFrames(in);
        return stepReader(f, readerOptions(in), selectedStep(in, f.axis));
    }
    ReaderOptions ro = readerOptions(in);
    if (timeSeries) {
        std::vector<std::string> frames = expandFrameList(in.input);
        return [frames, ro] { return openTimeSeries(frames, ro); };
    }
    if (!std::filesystem::exists(in.input) && in.input.find('.') == std::string::npos &&
        in.input.find('/') == std::string::npos)
        throw Error("'" + in.input + "' is neither a data set name nor an existing file");
    return [path = in.input, ro] { return openVolume(path, ro); };
}

FieldSet loadFields(VolumeReader& v, const std::string& name, const WChoice& w, VolumeReader* userW, bool nanAsSolid) {
    if (v.components() != 3)
        throw Error("'" + name + "' holds " + std::to_string(v.components()) +
                    " components per node; a velocity field needs 3");
    checkDims(v.lattice().dims, 3);  // the dense path holds the whole field: refuse before allocating
    const NanPolicy nan = nanAsSolid ? NanPolicy::Solid : NanPolicy::Refuse;
    // `what`: the field as messages quote it.
    auto read = [&](VolumeReader& r, const std::string& what) {
        Grid g(r.lattice(), r.components());
        const MarkCounts m = readMarked(r, 0, r.lattice().dims[2], g.data.data(), nan);
        if (m.nonFinite)
            throw Error(what + " contains " + std::to_string(m.nonFinite) +
                        " NaN/Inf values; refusing (--nan-as-solid leaves their nodes out as no fluid)");
        return g;
    };
    Grid g = read(v, "'" + name + "'");
    if (!w.readsSecond()) return deriveFields(std::move(g), w);
    if (!userW)
        throw Error(w.kind == WChoice::Material ? "w = Da needs a time series (a series container or --series snapshots): "
                                                  "dv/dt comes from the neighbouring steps"
                                                : "w file '" + w.path + "' was not loaded");
    const std::string what = w.kind == WChoice::Material ? "dv/dt of '" + name + "'" : "'" + w.path + "'";
    if (userW->components() != 3) throw Error(what + " must hold a 3-component field");
    if (!userW->lattice().sameAs(v.lattice())) throw Error(what + " is not on the lattice of v");
    Grid user = read(*userW, what);
    return deriveFields(std::move(g), w, &user);
}

FieldSet loadFields(const InputOptions& in, bool timeSeries) {
    checkObserver(in);
    if (transformsPair(in)) {
        const PairSource p = inputPair(in, timeSeries);
        auto v = p.openV();
        auto w = p.openW ? p.openW() : nullptr;
        return loadFields(*v, p.name, p.w, w.get(), in.nanAsSolid);
    }
    WChoice w = WChoice::parse(in.w);
    if (in.series) {
        if (timeSeries) throw Error("--series (3D snapshots) and --time-series (2D frames stacked in space-time) exclude each other");
        if (w.kind == WChoice::File) throw Error("--w FILE names one field; a series takes w = a, b or Da");
        const SeriesFrames f = inputFrames(in);
        const std::size_t k = selectedStep(in, f.axis);
        auto v = stepReader(f, readerOptions(in), k)();
        auto dvdt = w.kind == WChoice::Material ? stepTimeDerivative(f, readerOptions(in), k)() : nullptr;
        return loadFields(*v, f.paths[k], w, dvdt.get(), in.nanAsSolid);
    }
    auto reader = inputFactory(in, timeSeries)();
    if (w.kind != WChoice::File) return loadFields(*reader, in.input, w, nullptr, in.nanAsSolid);
    // A raw w shares v's geometry unless the command line says otherwise.
    ReaderOptions ro = readerOptions(in);
    ro.dims = reader->lattice().dims;
    ro.haveDims = true;
    ro.origin = reader->lattice().origin;
    ro.spacing = reader->lattice().spacing;
    ro.maskArray.clear();  // the mask belongs to v
    auto wr = openVolume(w.path, ro);
    return loadFields(*reader, in.input, w, wr.get(), in.nanAsSolid);
}

}  // namespace pv
