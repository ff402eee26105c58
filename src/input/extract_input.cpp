// extractInput: containers through extractContainerLines, everything else through loadFields and extractFieldLines.
#include "input/extract_input.h"

#include "container/pvb_file.h"
#include "container/pvb_series.h"
#include "core/error.h"
#include "core/files.h"
#include "core/generators.h"
#include "input/pair_source.h"
#include "input/scene.h"

namespace pv {

LineOptions lineOptions(const Settings& s) {
    LineOptions o;
    o.tolerance = s.tolerance;
    o.minStrength = s.render.minStrength;
    o.minSwirl = s.render.minSwirl;
    o.cubic = s.render.cubic;
    return o;
}

ExtractResult extractInput(const InputOptions& in, bool timeSeries, const LineOptions& o) {
    checkLineOptions(o);  // before any data is read
    checkTimeAllowed(in);
    checkObserver(in);
    if (!timeSeries && !in.series && isSeriesInput(in)) {
        const PvbSeries series(in.input);
        return extractStepLines(series, selectedStep(in, series.axis()), o);
    }
    if (!timeSeries && isContainerInput(in)) return extractContainerLines(PvbFile(in.input), o);
    return extractFieldLines(loadFields(in, timeSeries), o);
}

void extractAllTimes(const InputOptions& in, const LineOptions& o, const StepLinesFn& each) {
    checkLineOptions(o);
    if (!isSeriesInput(in)) {
        if (!findGenerator(in.input)) InputFd exists(in.input);  // a missing file says so
        throw Error("--all-times extracts every step of a time series; '" + in.input + "' is a single field");
    }
    if (in.timeGiven) throw Error("--all-times extracts every step; --time picks one");
    checkObserver(in);
    if (!in.series) return extractSeriesLines(PvbSeries(in.input), o, each);
    const SeriesFrames frames = inputFrames(in);
    LineTracker tracker(frames.lattice);
    for (std::size_t k = 0; k < frames.axis.size(); ++k) {
        InputOptions step = in;
        step.time = frames.axis.times()[k];
        step.timeGiven = true;
        ExtractResult r = extractFieldLines(loadFields(step, false), o);
        const std::size_t continued = tracker.track(r.lines);
        each(k, step.time, r, continued);
    }
}

ExtractResult extractInput(const ReaderFactory& openV, const std::string& name, const WChoice& w,
                           const ReaderFactory& openW, const LineOptions& o, bool nanAsSolid) {
    checkLineOptions(o);
    if (w.kind == WChoice::File && !openW) throw Error("w file '" + w.path + "' has no reader");
    auto v = openV();
    auto user = w.kind == WChoice::File ? openW() : nullptr;
    return extractFieldLines(loadFields(*v, name, w, user.get(), nanAsSolid), o);
}

}  // namespace pv
