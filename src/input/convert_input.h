// The one builder of the converter's options, from the parameters a front end takes and the input it names.
#pragma once
#include <string>

#include "converter/convert.h"
#include "input/input.h"
#include "input/settings.h"

namespace pv {

// What a user asks of a conversion besides the input (the CLI's convert flags, Python's convert keywords).
struct ConvertParams {
    double radius = 0;           // mask dilation, world units; 0: one voxel
    double minStrength = -1;     // the strength criterion recorded in the container; < 0: kDefaultMinStrength
    std::string nan = "refuse";  // "refuse" NaN/Inf, or "zero" them
    bool nanAsSolid = false;     // NaN/Inf mark nodes that are no fluid (--nan-as-solid)
    int level = 3;               // zstd level, 1..22
    bool progress = false;       // a progress line on a terminal
};

// The conversion parameters of a front end's settings (radius, min strength, nan, nan as solid, level, progress).
ConvertParams convertParams(const Settings& s);

// The options for a named input (a data set, a file or a time series): w and its reader from in.w, provenance
// from its name. Throws pv::Error (the CLI's words) on bad parameters.
ConvertOptions convertOptions(const InputOptions& in, const ConvertParams& p);

// What a named input converts from: v's reader and the options (convertOptions), where --observer optimal or --w
// liutex ask for it the pair they make (input/pair_source.h): one field's, or each step's of series snapshots.
struct ConvertSource {
    ReaderFactory openV;  // null for series snapshots: convertSeries opens each step
    ConvertOptions options;
};
ConvertSource convertSource(const InputOptions& in, bool timeSeries, const ConvertParams& p);

// The same for readers of any source (arrays in memory): `w`, its reader for w = file, and `name` for provenance.
ConvertOptions convertOptions(const WChoice& w, ReaderFactory openW, const std::string& name, const ConvertParams& p);

// The velocity of `open`'s reader written densely to a .nrrd or .nhdr `path` (a Gerris snapshot's time kept as
// time:=), streamed: the form a solver's text output is kept in, a tenth of its size. Returns the reader's time (NaN
// when it records none). Throws pv::Error unless the input holds 3 components per node, naming it `name`.
double writeVelocitySnapshot(const ReaderFactory& open, const std::string& name, const std::string& path);

}  // namespace pv
