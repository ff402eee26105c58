// What the module's functions take as their field: a NumPy array read in place, a name the CLI understands, or an
// opened container; and the checks that turn bad arrays into pvcast.Error with one clear message.
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <optional>
#include <string>

#include "container/pvb_file.h"
#include "container/pvb_series.h"
#include "converter/memory_reader.h"
#include "input/input.h"
#include "input/settings.h"
#include "py_interrupt.h"

namespace pvpy {

namespace py = pybind11;

// An opened .pvb (pvcast.open): rendered paged out of core through the frame API, or extracted slab by slab. A series
// index opens as a series: `file` is then its first step, and a time picks the step a frame or extract shows.
struct Container {
    std::shared_ptr<const pv::PvbFile> file;
    std::shared_ptr<const pv::PvbSeries> series;
    std::string path;
};

// A field argument with everything a reader needs; holds the arrays, so the readers' pointers stay valid.
struct FieldInput {
    enum Kind { Array, Name, Opened } kind = Array;
    py::object keepV, keepW;      // the arrays read in place (Array)
    py::object keepMask;          // an array's fluid mask as float32 (mask_array given as an array)
    pv::MemoryVolume v, w, mask;  // where their samples lie
    bool nanAsSolid = false;      // NaN and Inf mark nodes that are no fluid (nan_as_solid)
    pv::WChoice wChoice;
    pv::InputOptions in;          // Name: a data set or file, as the CLI's input
    bool timeSeries = false;      // Name: a list of 2D frames
    std::shared_ptr<const pv::PvbFile> file;  // Opened
    std::shared_ptr<const pv::PvbSeries> series;  // Opened, or named: a series container
    std::optional<double> time;   // the time keyword: a series' step (nearest), or the tornado's parameter
    std::string filePath;                     // Opened: the container's (or series index's) path

    pv::ReaderFactory openV() const;  // with the fluid marks of an array mask_array
    pv::ReaderFactory openW() const;  // null unless w is an array
    // The files this input reads, as the file-role table holds them (core/file_roles.h): what a call's output is
    // checked against.
    pv::FileRoles roles() const;
};

// Removes and returns keyword w when it holds an array (a second field), which the parameter table cannot spell;
// None otherwise (w = "a", "b" or a file name stays a keyword like any other).
py::object takeArrayW(py::kwargs& kw);

// Removes and returns keyword mask_array when it holds an array (nz, ny, nx) of the nodes that hold flow (nonzero):
// the table spells mask_array as the CLI's --mask-array name only. None otherwise.
py::object takeArrayMask(py::kwargs& kw);

// Reads `v` (an ndarray (nz, ny, nx, 3) of float32 or float64, a data set or file name, or a Container) with the
// input settings (dims, time, array; spacing and origin of an array; w; nan_as_solid), `wArray` (from takeArrayW)
// and `maskArray` (from takeArrayMask); throws pv::Error with the message Python shows.
FieldInput fieldInput(const py::object& v, const pv::Settings& s, const py::object& wArray,
                      const py::object& maskArray = py::none());

// The container of the step f.time selects (the first without one): f's own, or its series' step.
std::shared_ptr<const pv::PvbFile> selectedContainer(const FieldInput& f);

}  // namespace pvpy
