// extractInput: containers through extractContainerLines, everything else through loadFields and extractFieldLines.
#include "input/extract_input.h"

#include "container/pvb_file.h"
#include "core/error.h"
#include "input/scene.h"

namespace pv {

LineOptions lineOptions(const Settings& s) {
    LineOptions o;
    o.tolerance = s.tolerance;
    o.minStrength = s.render.minStrength;
    o.minSwirl = s.render.minSwirl;
    return o;
}

ExtractResult extractInput(const InputOptions& in, bool timeSeries, const LineOptions& o) {
    checkLineOptions(o);  // before any data is read
    if (!timeSeries && isContainerInput(in)) return extractContainerLines(PvbFile(in.input), o);
    return extractFieldLines(loadFields(in, timeSeries), o);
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
