// A series container's lines step by step, tracked: what extract --all-times, Python and the ParaView reader share.
#pragma once
#include <cstddef>
#include <functional>
#include <vector>

#include "container/extract_lines.h"
#include "container/pvb_series.h"
#include "core/line_tracks.h"

namespace pv {

// Track ids across a series' steps, handed their lines one step at a time in step order (assignTracks); only the
// step before is kept.
class LineTracker {
public:
    explicit LineTracker(const Lattice& L) : lattice_(L) {}
    // Gives `lines` the ids of the lines of the step before that they continue and new ids to the rest; returns
    // how many continue one.
    std::size_t track(std::vector<PolyLine>& lines);
    long long tracks() const { return nextId_; }  // ids handed out so far

private:
    Lattice lattice_;
    std::vector<PolyLine> prev_;
    long long nextId_ = 0;
};

// Step k's lines: extractContainerLines of its container over cells [z0, z1) (the whole lattice by default).
ExtractResult extractStepLines(const PvbSeries& s, std::size_t k, const LineOptions& o, int z0 = 0, int z1 = -1,
                               int slabCells = 32);

// Every step's lines in step order, tracked (LineTracker), each handed to `each` as soon as it is made, so a long
// series holds two steps' lines at a time.
using StepLinesFn = std::function<void(std::size_t step, double time, ExtractResult& lines, std::size_t continued)>;
void extractSeriesLines(const PvbSeries& s, const LineOptions& o, const StepLinesFn& each);

}  // namespace pv
