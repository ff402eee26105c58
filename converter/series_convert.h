// 3D time series: frames (one 3D snapshot per file, any reader) and their conversion into a series container.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "converter/convert.h"
#include "core/time_axis.h"

namespace pv {

// The snapshots of a series and their times.
struct SeriesFrames {
    std::vector<std::string> paths;
    TimeAxis axis;
    Lattice lattice;
};

// The frames a glob, comma list or @list file names (expandFrameList), each opened once and checked: a 3D volume of
// 3 components, all on one lattice. Times are the frames' own where they record them (Gerris), checked against
// ro.dt when `dtGiven`; otherwise step k is at k * ro.dt.
SeriesFrames seriesFrames(const std::string& globOrList, const ReaderOptions& ro, bool dtGiven);

// Step k's readers: v, and dv/dt by timeDerivativeStencil over the neighbouring frames (for w = Da).
ReaderFactory stepReader(const SeriesFrames& f, const ReaderOptions& ro, std::size_t k);
ReaderFactory stepTimeDerivative(const SeriesFrames& f, const ReaderOptions& ro, std::size_t k);

// Where convertSeries puts step k of the series whose index is `indexPath`: "<stem>.steps/step-NNNNN.pvb" beside it,
// as the index names it (relative) and as this process opens it.
std::string seriesStepName(const std::string& indexPath, std::size_t k);
std::string seriesStepPath(const std::string& indexPath, std::size_t k);

struct SeriesConvertStats {
    std::size_t steps = 0, converted = 0, reused = 0;
    double seconds = 0;
    std::uint64_t bytes = 0;  // every step container's file size
};

// Converts step after step (each as convertToPvb does, in its bounded memory; w = Da reads dv/dt from the
// neighbouring frames as it goes), then writes the index atomically. A step whose container exists and records the
// same source key (the frames it reads, their sizes, modification times and times, and the options) is kept as it
// is, so an interrupted conversion resumes where it stopped. onStep(k, stats, reused) runs after each step.
SeriesConvertStats convertSeries(const SeriesFrames& frames, const ReaderOptions& ro, const std::string& indexPath,
                                 const ConvertOptions& opts,
                                 const std::function<void(std::size_t, const ConvertStats&, bool)>& onStep = {});

}  // namespace pv
