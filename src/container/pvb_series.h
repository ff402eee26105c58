// A time series of .pvb containers: a small index file (magic PVSERIES, then JSON) naming one container per step.
//
// Each step is an ordinary container (the brick format and the paging are those of one step), so a step can be
// rendered, inspected or copied alone, a series grows or resumes step by step, and a step's file stays the size of
// one snapshot however long the series. Paths in the index are relative to the index's directory.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "container/pvb_file.h"
#include "core/grid.h"
#include "core/time_axis.h"

namespace pv {

constexpr char kSeriesMagic[8] = {'P', 'V', 'S', 'E', 'R', 'I', 'E', 'S'};
constexpr int kSeriesVersion = 1;

struct SeriesStep {
    double time = 0;
    std::string file;  // relative to the index's directory (or absolute)
};

struct SeriesIndex {
    Lattice lattice;            // every step's
    std::string w;              // the w every step was converted with ("Da", "a", ...)
    std::vector<SeriesStep> steps;
    std::string provenance;     // "key: value" lines, like a container's
};

// Writes the index atomically; throws pv::Error.
void writeSeriesIndex(const std::string& path, const SeriesIndex& index);

// True when the path is a regular file that starts with the series magic (never blocks on a FIFO).
bool isPvbSeries(const std::string& path);

// An open series: the index read and checked; step containers are opened when asked for.
class PvbSeries {
public:
    explicit PvbSeries(const std::string& path);  // throws pv::Error naming what is wrong

    const std::string& path() const { return path_; }
    const SeriesIndex& index() const { return index_; }
    const TimeAxis& axis() const { return axis_; }
    const Lattice& lattice() const { return index_.lattice; }
    std::size_t size() const { return index_.steps.size(); }
    // The path of step k's container as this process opens it.
    std::string stepPath(std::size_t k) const;
    // Opens step k's container and checks that it is the step the index names (its lattice and w).
    std::shared_ptr<const PvbFile> openStep(std::size_t k) const;

private:
    std::string path_;
    std::string dir_;
    SeriesIndex index_;
    TimeAxis axis_;
};

}  // namespace pv
