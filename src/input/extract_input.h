// The extraction behind `pvcast extract` and Python's extract: whatever the input, the library's one pipeline.
#pragma once
#include "container/extract_lines.h"
#include "converter/convert.h"
#include "input/input.h"
#include "input/settings.h"

namespace pv {

// The line options of a front end's settings (tolerance, min strength, min swirl).
LineOptions lineOptions(const Settings& s);

// The lines of a named input: a .pvb container slab by slab from its bricks (extractContainerLines), a data set,
// file or time series through its dense fields (extractFieldLines). Throws pv::Error on bad input or options.
ExtractResult extractInput(const InputOptions& in, bool timeSeries, const LineOptions& o);

// The same for readers of any source (arrays in memory): v from `openV`, named `name` in messages; w as the
// converter takes it, `openW` giving the second field for w = file; nanAsSolid as loadFields takes it.
ExtractResult extractInput(const ReaderFactory& openV, const std::string& name, const WChoice& w,
                           const ReaderFactory& openW, const LineOptions& o, bool nanAsSolid = false);

}  // namespace pv
