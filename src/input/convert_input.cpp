// convertOptions: parameters checked and turned into ConvertOptions once, for the CLI, Python and the scenes.
#include "input/convert_input.h"

#include <cmath>

#include "container/strength.h"
#include "converter/field_io.h"
#include "core/error.h"
#include "input/pair_source.h"

namespace pv {

ConvertParams convertParams(const Settings& s) {
    ConvertParams p;
    p.radius = s.render.radius;
    p.minStrength = s.render.minStrength;
    p.nan = s.nan;
    p.nanAsSolid = s.in.nanAsSolid;
    p.level = s.zstdLevel;
    p.progress = s.progress;
    return p;
}

ConvertOptions convertOptions(const WChoice& w, ReaderFactory openW, const std::string& name, const ConvertParams& p) {
    if (p.nan != "refuse" && p.nan != "zero") throw Error("--nan must be refuse or zero, got '" + p.nan + "'");
    if (p.level < 1 || p.level > 22) throw Error("--level must be a zstd level from 1 to 22");
    if (!(p.radius >= 0 && std::isfinite(p.radius))) throw Error("--radius must be a positive number of world units");
    checkMinStrength(p.minStrength);
    if (w.kind == WChoice::File && !openW) throw Error("w file '" + w.path + "' has no reader");
    ConvertOptions o;
    o.w = w;
    o.openW = std::move(openW);
    o.radius = p.radius;
    o.minStrength = resolveMinStrength(p.minStrength, -1);
    o.nanToZero = p.nan == "zero";
    o.nanAsSolid = p.nanAsSolid;
    o.zstdLevel = p.level;
    o.progress = p.progress;
    o.provenance = "input: " + name + "\n";
    return o;
}

ConvertOptions convertOptions(const InputOptions& in, const ConvertParams& p) {
    const WChoice w = WChoice::parse(in.w);
    // A series' steps get dv/dt from their neighbours as convertSeries goes; one field has no neighbours.
    if (w.kind == WChoice::Material && !in.series)
        throw Error("w = Da needs a time series: convert the snapshots with --series (dv/dt comes from the "
                    "neighbouring steps)");
    ReaderFactory openW;
    if (w.kind == WChoice::File) {
        InputOptions win = in;
        win.input = w.path;
        win.maskArray.clear();  // the mask belongs to v
        openW = inputFactory(win, false);
    }
    return convertOptions(w, std::move(openW), in.input, p);
}

ConvertSource convertSource(const InputOptions& in, bool timeSeries, const ConvertParams& p) {
    checkObserver(in);
    ConvertSource c;
    if (!transformsPair(in)) {
        c.options = convertOptions(in, p);
        if (!in.series) c.openV = inputFactory(in, timeSeries);
        return c;
    }
    if (!in.series) {
        const PairSource s = inputPair(in, timeSeries);
        c.openV = s.openV;
        c.options = convertOptions(s.w, s.openW, s.name, p);
        return c;
    }
    // Each step sets its own w (a file: the pair's second field) and reader as convertSeries reaches it.
    c.options = convertOptions(WChoice{}, nullptr, in.input, p);
    c.options.stepPairName = transformName(in);
    c.options.stepPairReadsNeighbours = in.observer == "optimal";
    auto frames = std::make_shared<const SeriesFrames>(inputFrames(in));
    c.options.stepPair = [in, frames](std::size_t k, ReaderFactory& openV, WChoice& w, ReaderFactory& openW) {
        const PairSource s = stepPair(in, *frames, k);
        openV = s.openV;
        w = s.w;
        openW = s.openW;
    };
    return c;
}

double writeVelocitySnapshot(const ReaderFactory& open, const std::string& name, const std::string& path) {
    auto reader = open();
    if (reader->components() != 3)
        throw Error("'" + name + "' holds " + std::to_string(reader->components()) +
                    " components per node; a velocity field needs 3");
    writeNrrd(path, *reader);
    return reader->time();
}

}  // namespace pv
