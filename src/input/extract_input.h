// The extraction behind `pvcast extract` and Python's extract: whatever the input, the library's one pipeline.
#pragma once
#include "container/extract_lines.h"
#include "container/series_lines.h"
#include "converter/convert.h"
#include "input/input.h"
#include "input/settings.h"

namespace pv {

// The line options of a front end's settings (tolerance, min strength, min swirl, reconstruction).
LineOptions lineOptions(const Settings& s);

// The lines of a named input: a .pvb container slab by slab from its bricks (extractContainerLines), a series
// container's step nearest in.time (the first without a time; extractStepLines), a data set, file, 2D time series
// or series snapshots' step through its dense fields (extractFieldLines; w = Da from the neighbouring snapshots).
// Throws pv::Error on bad input or options, and for a time asked of an input without a time axis.
ExtractResult extractInput(const InputOptions& in, bool timeSeries, const LineOptions& o);

// Every step of a series input (a series container: extractSeriesLines; series snapshots: each step's dense
// fields), tracked from step to step (LineTracker), handed to `each` in step order. Throws pv::Error for an input
// without a time axis or with a time asked for (every step is extracted).
void extractAllTimes(const InputOptions& in, const LineOptions& o, const StepLinesFn& each);

// The same for readers of any source (arrays in memory): v from `openV`, named `name` in messages; w as the
// converter takes it, `openW` giving the second field for w = file; nanAsSolid as loadFields takes it.
ExtractResult extractInput(const ReaderFactory& openV, const std::string& name, const WChoice& w,
                           const ReaderFactory& openW, const LineOptions& o, bool nanAsSolid = false);

}  // namespace pv
