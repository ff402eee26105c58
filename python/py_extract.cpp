// pvcast.extract and pvcast.Lines: the explicit lines of the CLI's `extract`, as NumPy arrays and as vtkPolyData.
#include <pybind11/eval.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "container/extract_lines.h"
#include "container/series_lines.h"
#include "core/error.h"
#include "core/line_stats.h"
#include "core/output_formats.h"
#include "core/vtk_write.h"
#include "input/extract_input.h"
#include "py_input.h"
#include "py_params.h"

namespace pvpy {

namespace {

// The lines of one extraction, flattened the way VTK stores polylines: points of line i are
// points[offsets[i]:offsets[i + 1]]; per line its id, whether it is closed, its length and coreline share.
struct Lines {
    pv::ExtractResult result;
    pv::FileRoles inputs;  // the files the lines were extracted from: write_vtk never replaces one
    py::array_t<double> points;
    py::array_t<std::int64_t> offsets, lineId;
    py::array_t<std::int32_t> cls;
    py::array_t<float> swirl, residual;
    py::array_t<bool> closed;
    py::array_t<double> length, coreShare;
    py::array_t<std::int64_t> track;  // per line; -1 outside a time series
    py::object time;                  // the step's time, None for a single field

    explicit Lines(pv::ExtractResult r, py::object t = py::none()) : result(std::move(r)), time(std::move(t)) {
        std::size_t n = 0;
        for (const auto& l : result.lines) n += l.points.size();
        const std::size_t L = result.lines.size();
        points = py::array_t<double>({py::ssize_t(n), py::ssize_t(3)});
        offsets = py::array_t<std::int64_t>(py::ssize_t(L + 1));
        lineId = py::array_t<std::int64_t>(py::ssize_t(L));
        cls = py::array_t<std::int32_t>(py::ssize_t(n));
        swirl = py::array_t<float>(py::ssize_t(n));
        residual = py::array_t<float>(py::ssize_t(n));
        closed = py::array_t<bool>(py::ssize_t(L));
        length = py::array_t<double>(py::ssize_t(L));
        coreShare = py::array_t<double>(py::ssize_t(L));
        track = py::array_t<std::int64_t>(py::ssize_t(L));
        auto tr = track.mutable_unchecked<1>();
        auto p = points.mutable_unchecked<2>();
        auto o = offsets.mutable_unchecked<1>();
        auto id = lineId.mutable_unchecked<1>();
        auto c = cls.mutable_unchecked<1>();
        auto s = swirl.mutable_unchecked<1>();
        auto r2 = residual.mutable_unchecked<1>();
        auto cl = closed.mutable_unchecked<1>();
        auto len = length.mutable_unchecked<1>();
        auto share = coreShare.mutable_unchecked<1>();
        py::ssize_t q = 0;
        for (std::size_t i = 0; i < L; ++i) {
            const pv::PolyLine& l = result.lines[i];
            const py::ssize_t li = py::ssize_t(i);
            const pv::LineMeasure m = pv::measureLine(l);
            o(li) = q;
            id(li) = std::int64_t(i);
            cl(li) = l.closed;
            len(li) = m.length;
            share(li) = m.coreShare;
            tr(li) = l.track;
            for (std::size_t k = 0; k < l.points.size(); ++k, ++q) {
                for (int a = 0; a < 3; ++a) p(q, a) = l.points[k][std::size_t(a)];
                c(q) = l.cls[k];
                s(q) = l.swirl[k];
                r2(q) = l.residual[k];
            }
        }
        o(py::ssize_t(L)) = q;
    }
};

// What `pvcast extract` does for each kind of input, through the same library calls: an opened series' step
// nearest the time keyword is the container extractStepLines reads.
pv::ExtractResult extractField(const FieldInput& f, const pv::LineOptions& o) {
    if (f.kind == FieldInput::Opened) return pv::extractContainerLines(*selectedContainer(f), o);
    if (f.kind == FieldInput::Name) return pv::extractInput(f.in, false, o);
    return pv::extractInput(f.openV(), "v", f.wChoice, f.openW(), o, f.nanAsSolid);
}

// Lines.to_vtk: the vtkPolyData PVLines outputs (pvcastLinesToPolyData in the plugin), built with ParaView's VTK
// (`import vtk` of python3-paraview), so it goes straight into a pipeline or a writer.
const char* kToVtk = R"(
def _lines_to_vtk(lines):
    import numpy as np
    from vtkmodules.util import numpy_support as ns
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    def cells(ids, starts):
        a = vtkCellArray()
        a.SetData(ns.numpy_to_vtkIdTypeArray(np.asarray(starts, dtype=ns.ID_TYPE_CODE), deep=True),
                  ns.numpy_to_vtkIdTypeArray(np.asarray(ids, dtype=ns.ID_TYPE_CODE), deep=True))
        return a
    o = lines.offsets
    count = np.diff(o)
    verts = np.flatnonzero(count == 1)
    polys = np.flatnonzero(count >= 2)
    conn, starts = [], [0]
    for i in polys:  # a closed line repeats its first point index
        ids = list(range(o[i], o[i + 1])) + ([o[i]] if lines.closed[i] else [])
        conn += ids
        starts.append(starts[-1] + len(ids))
    pd = vtkPolyData()
    pts = vtkPoints()
    pts.SetData(ns.numpy_to_vtk(np.ascontiguousarray(lines.points), deep=True))
    pd.SetPoints(pts)
    pd.SetVerts(cells(o[verts], np.arange(len(verts) + 1)))
    pd.SetLines(cells(conn, starts))
    def add(data, name, values):
        a = ns.numpy_to_vtk(np.ascontiguousarray(values), deep=True)
        a.SetName(name)
        data.AddArray(a)
    add(pd.GetPointData(), "class", lines.line_class)
    add(pd.GetPointData(), "swirling_strength", lines.swirl)
    add(pd.GetPointData(), "residual", lines.residual)
    if (lines.track_id >= 0).any():  # a time series' step: the point array the ParaView reader gives
        add(pd.GetPointData(), "track_id", np.repeat(lines.track_id, count).astype(np.int32))
    pd.GetPointData().SetActiveScalars("class")
    order = np.concatenate([verts, polys])  # VTK numbers vertex cells before line cells
    add(pd.GetCellData(), "line_id", lines.line_id[order])
    add(pd.GetCellData(), "closed", lines.closed[order].astype(np.uint8))
    add(pd.GetCellData(), "length", lines.length[order])
    add(pd.GetCellData(), "coreline_share", lines.coreline_share[order])
    return pd
)";

}  // namespace

void defineExtract(py::module_& m) {
    py::dict ns;
    ns["__builtins__"] = py::module_::import("builtins");
    py::exec(kToVtk, ns);
    py::object toVtk = ns["_lines_to_vtk"];
    py::class_<Lines>(m, "Lines", "Explicit PV lines: points (N, 3) in world coordinates (x, y, z), offsets (L + 1) "
                                  "with line i = points[offsets[i]:offsets[i + 1]], per point line_class (1 = vortex "
                                  "coreline, 0 = bifurcation line), swirl and residual, per line line_id, closed, "
                                  "length (world units) and coreline_share (the share of its length that is vortex "
                                  "coreline). A line of one point is an isolated point.")
        .def_readonly("points", &Lines::points)
        .def_readonly("offsets", &Lines::offsets)
        .def_readonly("line_class", &Lines::cls)
        .def_readonly("swirl", &Lines::swirl)
        .def_readonly("residual", &Lines::residual)
        .def_readonly("line_id", &Lines::lineId)
        .def_readonly("closed", &Lines::closed)
        .def_readonly("length", &Lines::length)
        .def_readonly("coreline_share", &Lines::coreShare)
        .def_readonly("track_id", &Lines::track, "per line: the id it shares with the line it continues in the step "
                                                 "before (extract_all_times), -1 outside a time series")
        .def_readonly("time", &Lines::time, "the step's time (a time series), None for a single field")
        .def_property_readonly("faces_tested", [](const Lines& l) { return l.result.facesTested; })
        .def_property_readonly("faces_kept", [](const Lines& l) { return l.result.facesKept; })
        .def_property_readonly("face_points", [](const Lines& l) { return l.result.facePoints; })
        .def("__len__", [](const Lines& l) { return l.result.lines.size(); })
        .def(
            "write_vtk",
            [](const Lines& l, const std::string& path) {
                l.inputs.checkWrite("write_vtk's path", path);  // roles first, as the CLI
                pv::outputFormat("extract", path, "path");         // names the argument, not the CLI's -o
                ReleasedCall release;
                pv::writeLines(path, l.result);
            },
            py::arg("path"),
            "Writes the lines as `pvcast extract -o` does, atomically: legacy VTK polydata for a .vtk path, VTK XML "
            "PolyData for .vtp.")
        .def(
            "to_vtk", [toVtk](const py::object& self) { return toVtk(self); },
            "The lines as a vtkPolyData (ParaView's VTK, `import vtk`), with the arrays PVLines outputs: per point "
            "class, swirling_strength, residual; per cell line_id, closed, length, coreline_share.")
        .def("__repr__", [](const Lines& l) {
            return "<pvcast.Lines: " + pv::lineSummary(l.result.lines) + ", " + std::to_string(l.points.shape(0)) +
                   " points>";
        });

    m.def(
        "extract",
        [](const py::object& v, py::kwargs kw) {
            pv::Settings s;
            const py::object wArray = takeArrayW(kw), maskArray = takeArrayMask(kw);
            applyKeywords(s, kw, pv::kCmdExtract, KeywordSet::All, "extract");
            FieldInput f = fieldInput(v, s, wArray, maskArray);
            const pv::LineOptions o = pv::lineOptions(s);
            pv::ExtractResult r;
            {
                ReleasedCall release;
                r = extractField(f, o);
            }
            for (const std::string& n : r.notes)
                if (PyErr_WarnEx(PyExc_UserWarning, n.c_str(), 1) != 0) throw py::error_already_set();
            Lines lines(std::move(r));
            lines.inputs = f.roles();
            return lines;
        },
        py::arg("v"),
        (R"(Explicit PV lines, as `pvcast extract` writes them.

v: a NumPy array (nz, ny, nx, 3) of float32 or float64 (read in place; copied once into the float32 grid the
   derivatives need, as the CLI copies a file), a data set name or file name (as the CLI's input), or a Container
   from pvcast.open (extracted slab by slab).
w: also a second array shaped like v.
min_strength: unset, 0.1 or the criterion a container records; below a container's, the CLI's note comes as a
   UserWarning (its mask holds no weaker lines).
Keywords, as `pvcast extract` takes them (the flags with '_' for '-'):
)" + keywordDoc(pv::kCmdExtract, KeywordSet::All))
            .c_str());

    m.def(
        "extract_all_times",
        [](const py::object& v, py::kwargs kw) {
            pv::Settings s;
            applyKeywords(s, kw, pv::kCmdExtract, KeywordSet::All, "extract_all_times");
            FieldInput f = fieldInput(v, s, py::none());
            if (f.kind == FieldInput::Array || (f.kind == FieldInput::Opened && !f.series))
                throw pv::Error("extract_all_times needs a time series (a series container or series=True snapshots)");
            if (f.time) throw pv::Error("extract_all_times extracts every step; time picks one");
            const pv::LineOptions o = pv::lineOptions(s);
            std::vector<std::pair<double, pv::ExtractResult>> steps;
            {
                py::gil_scoped_release release;
                auto keep = [&](std::size_t, double t, pv::ExtractResult& r, std::size_t) {
                    steps.emplace_back(t, std::move(r));
                };
                if (f.kind == FieldInput::Opened) pv::extractSeriesLines(*f.series, o, keep);
                else pv::extractAllTimes(f.in, o, keep);
            }
            py::list out;
            for (auto& [t, r] : steps) out.append(Lines(std::move(r), py::float_(t)));
            return out;
        },
        py::arg("v"),
        (R"(The lines of every step of a series container, as `pvcast extract --all-times` writes them: a list of Lines
(one per step, each with its .time), whose track_id follows each line to the step after where it continues.
Keywords, as for extract:
)" + keywordDoc(pv::kCmdExtract, KeywordSet::All))
            .c_str());
}

}  // namespace pvpy
