// LineTracker and the series' step extraction: extractContainerLines per step, assignTracks between steps.
#include "container/series_lines.h"

#include <set>

namespace pv {

std::size_t LineTracker::track(std::vector<PolyLine>& lines) {
    assignTracks(prev_, lines, lattice_, nextId_);
    std::set<long long> before;
    for (const PolyLine& p : prev_) before.insert(p.track);
    std::size_t continued = 0;
    for (const PolyLine& l : lines) continued += before.count(l.track);
    prev_ = lines;
    return continued;
}

ExtractResult extractStepLines(const PvbSeries& s, std::size_t k, const LineOptions& o, int z0, int z1, int slabCells) {
    return extractContainerLines(*s.openStep(k), o, z0, z1, slabCells);
}

void extractSeriesLines(const PvbSeries& s, const LineOptions& o, const StepLinesFn& each) {
    checkLineOptions(o);
    LineTracker tracker(s.lattice());
    for (std::size_t k = 0; k < s.size(); ++k) {
        ExtractResult r = extractStepLines(s, k, o);
        const std::size_t continued = tracker.track(r.lines);
        each(k, s.axis().times()[k], r, continued);
    }
}

}  // namespace pv
