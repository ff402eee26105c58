// Opens what the command line names: a data set, a file of any supported format, a 2D time series, or a 3D series
// (a series container, or a list of 3D snapshots).
#pragma once
#include "converter/convert.h"
#include "converter/series_convert.h"
#include "core/fields.h"
#include "core/file_roles.h"
#include "core/grid.h"
#include "core/time_axis.h"

namespace pv {

// Where the velocity field comes from and which w goes with it.
struct InputOptions {
    std::string input;       // a generator name or a file (.nhdr, .nrrd, raw)
    Dims dims{0, 0, 0};      // generators: resolution; raw files: required
    Vec3d spacing{1, 1, 1};  // raw files only
    Vec3d origin{0, 0, 0};   // raw files only
    std::string w = "a";     // a, b, Da (series only), liutex or the path of a second field on the same lattice
    std::string observer = "none";  // "optimal": the PV pair of the flow the optimal local observer sees (series only)
    int observerRadius = 2;  // its neighbourhood U: a cube of 2R + 1 nodes a side
    double time = 0;         // the tornado's time parameter; for a series, the step nearest to it (with timeGiven)
    bool timeGiven = false;  // `time` was asked for; a series without it shows its first step
    bool series = false;     // the input names 3D snapshots (a glob, a comma list or @listfile), one per step
    std::string type = "f32";      // raw files: f32 or f64
    std::string endian = "little"; // raw files
    int components = 3;            // raw files: values per node (2D frames may hold 2)
    std::string array;       // .vti/.vtk: point array name
    std::string grid;        // .vdb: grid name
    double dt = 1;           // 2D time series: time step between frames; 3D series: between snapshots without times
    bool dtGiven = false;    // dt was asked for: snapshots that record their times are checked against it
    std::string maskArray;   // --mask-array: which nodes hold flow (ReaderOptions::maskArray)
    bool nanAsSolid = false; // --nan-as-solid: NaN/Inf mark nodes that are no fluid instead of refusing the input
};


ReaderOptions readerOptions(const InputOptions& in);

// Whether the input is a 3D time series: a series container, or snapshots named with `series`.
bool isSeriesInput(const InputOptions& in);
// A series input's frames (series snapshots only; a series container has its own PvbSeries).
SeriesFrames inputFrames(const InputOptions& in);
// The step `in.time` selects on `axis` (the first without a time); refuses a time beyond the axis' range.
std::size_t selectedStep(const InputOptions& in, const TimeAxis& axis);
// Refuses a time asked of an input that has no time axis (a data set's is its generator's parameter, which the
// tornado uses and the others ignore).
void checkTimeAllowed(const InputOptions& in);

// The files this input reads, into a command's role table: the data file (or a time series' frames or 3D
// snapshots and its @list; a series index and its step containers), and the w file. A data set name reads no
// file; a frame list that does not expand is left to the reader's message.
void addInputRoles(FileRoles& roles, const InputOptions& in, bool timeSeries);

// Opens a fresh reader on each call (the converter reads its input twice).
ReaderFactory inputFactory(const InputOptions& in, bool timeSeries);

// v on the whole lattice, with w derived or read; for the dense render and extract paths. A series of snapshots
// gives the selected step (w = Da reads dv/dt from its neighbours).
FieldSet loadFields(const InputOptions& in, bool timeSeries);

// The same from open readers (any source, e.g. arrays in memory): v from `v`, named `name` in messages, and for
// w = file the second field from `userW` (named w.path), for w = Da dv/dt, on v's lattice. Refuses what loadFields
// refuses, in its words; NaN and Inf are refused unless nanAsSolid makes them the marks of nodes that are no fluid.
FieldSet loadFields(VolumeReader& v, const std::string& name, const WChoice& w, VolumeReader* userW,
                    bool nanAsSolid = false);

}  // namespace pv
