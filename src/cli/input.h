// Opens what the command line names: a data set, a file of any supported format, or a 2D time series.
#pragma once
#include "cli/command_line.h"
#include "converter/convert.h"
#include "core/fields.h"

namespace pv {

ReaderOptions readerOptions(const InputOptions& in);

// Opens a fresh reader on each call (the converter reads its input twice).
ReaderFactory inputFactory(const InputOptions& in, bool timeSeries);

// v on the whole lattice, with w derived or read; for the dense render and extract paths.
FieldSet loadFields(const InputOptions& in, bool timeSeries);

}  // namespace pv
