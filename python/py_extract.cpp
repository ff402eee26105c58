// pvcast.extract and pvcast.Lines: the explicit lines of the CLI's `extract`, as NumPy arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "container/box_fields.h"
#include "core/error.h"
#include "core/extract.h"
#include "core/line_pieces.h"
#include "core/line_tracks.h"
#include "core/mask.h"
#include "core/vtk_write.h"
#include "input/scene.h"
#include "py_input.h"
#include "py_params.h"

namespace pvpy {

namespace {

// The lines of one extraction, flattened the way VTK stores polylines: points of line i are
// points[offsets[i]:offsets[i + 1]].
struct Lines {
    pv::ExtractResult result;
    py::array_t<double> points;
    py::array_t<std::int64_t> offsets;
    py::array_t<std::int32_t> cls;
    py::array_t<float> swirl, residual;
    py::array_t<bool> closed;
    py::array_t<std::int64_t> track;  // per line; -1 outside a time series
    py::object time;                  // the step's time, None for a single field

    explicit Lines(pv::ExtractResult r, py::object t = py::none()) : result(std::move(r)), time(std::move(t)) {
        std::size_t n = 0;
        for (const auto& l : result.lines) n += l.points.size();
        const std::size_t L = result.lines.size();
        points = py::array_t<double>({py::ssize_t(n), py::ssize_t(3)});
        offsets = py::array_t<std::int64_t>(py::ssize_t(L + 1));
        cls = py::array_t<std::int32_t>(py::ssize_t(n));
        swirl = py::array_t<float>(py::ssize_t(n));
        residual = py::array_t<float>(py::ssize_t(n));
        closed = py::array_t<bool>(py::ssize_t(L));
        track = py::array_t<std::int64_t>(py::ssize_t(L));
        auto tr = track.mutable_unchecked<1>();
        auto p = points.mutable_unchecked<2>();
        auto o = offsets.mutable_unchecked<1>();
        auto c = cls.mutable_unchecked<1>();
        auto s = swirl.mutable_unchecked<1>();
        auto r2 = residual.mutable_unchecked<1>();
        auto cl = closed.mutable_unchecked<1>();
        py::ssize_t q = 0;
        for (std::size_t i = 0; i < L; ++i) {
            const pv::PolyLine& l = result.lines[i];
            o(py::ssize_t(i)) = q;
            cl(py::ssize_t(i)) = l.closed;
            tr(py::ssize_t(i)) = l.track;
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

// What `pvcast extract` does for each kind of input, with the per-point swirl threshold after it.
pv::ExtractResult extractInput(const FieldInput& f, const pv::ExtractOptions& eo) {
    std::shared_ptr<const pv::PvbFile> file = selectedContainer(f);
    if (f.kind == FieldInput::Name && pv::isContainerInput(f.in)) file = std::make_shared<const pv::PvbFile>(f.in.input);
    if (file) return pv::extractContainer(*file, eo, 0, file->info().lattice.dims[2] - 1);
    pv::FieldSet fs;
    if (f.kind == FieldInput::Name) {
        fs = pv::loadFields(f.in, false);
    } else {
        auto v = f.openV()();
        pv::ReaderFactory openW = f.openW();
        auto w = openW ? openW() : nullptr;
        fs = pv::loadFields(*v, "v", f.wChoice, w.get());
    }
    return pv::extractLines(fs, pv::computeFaceFlags(fs), eo);
}

}  // namespace

void defineExtract(py::module_& m) {
    py::class_<Lines>(m, "Lines", "Explicit PV lines: points (N, 3) in world coordinates (x, y, z), offsets (L + 1) "
                                  "with line i = points[offsets[i]:offsets[i + 1]], per point line_class (1 = vortex "
                                  "coreline, 0 = bifurcation line), swirl and residual, per line closed.")
        .def_readonly("points", &Lines::points)
        .def_readonly("offsets", &Lines::offsets)
        .def_readonly("line_class", &Lines::cls)
        .def_readonly("swirl", &Lines::swirl)
        .def_readonly("residual", &Lines::residual)
        .def_readonly("closed", &Lines::closed)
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
                py::gil_scoped_release release;
                pv::writeVtkLines(path, l.result);
            },
            py::arg("path"), "Writes the lines as `pvcast extract -o` does: legacy VTK polydata, atomically.")
        .def("__repr__", [](const Lines& l) {
            return "<pvcast.Lines: " + std::to_string(l.result.lines.size()) + " lines, " +
                   std::to_string(l.points.shape(0)) + " points>";
        });

    m.def(
        "extract",
        [](const py::object& v, py::kwargs kw) {
            pv::Settings s;
            const py::object wArray = takeArrayW(kw);
            applyKeywords(s, kw, pv::kCmdExtract, KeywordSet::All, "extract");
            FieldInput f = fieldInput(v, s, wArray);
            pv::ExtractOptions eo;
            eo.tolerance = s.tolerance;
            pv::ExtractResult r;
            {
                py::gil_scoped_release release;
                r = extractInput(f, eo);
                pv::keepSwirling(r.lines, s.render.minSwirl);
            }
            return Lines(std::move(r));
        },
        py::arg("v"),
        (R"(Explicit PV lines, as `pvcast extract` writes them.

v: a NumPy array (nz, ny, nx, 3) of float32 or float64 (read in place; copied once into the float32 grid the
   derivatives need, as the CLI copies a file), a data set name or file name (as the CLI's input), or a Container
   from pvcast.open (extracted slab by slab).
w: also a second array shaped like v.
Keywords, as `pvcast extract` takes them (the flags with '_' for '-'):
)" + keywordDoc(pv::kCmdExtract, KeywordSet::All))
            .c_str());

    m.def(
        "extract_all_times",
        [](const py::object& v, py::kwargs kw) {
            pv::Settings s;
            applyKeywords(s, kw, pv::kCmdExtract, KeywordSet::All, "extract_all_times");
            FieldInput f = fieldInput(v, s, py::none());
            if (!f.series) throw pv::Error("extract_all_times needs a series container (pvcast.open of a series index)");
            if (f.time) throw pv::Error("extract_all_times extracts every step; time picks one");
            std::vector<std::pair<double, pv::ExtractResult>> steps;
            {
                py::gil_scoped_release release;
                pv::ExtractOptions eo;
                eo.tolerance = s.tolerance;
                std::vector<pv::PolyLine> prev;
                long long next = 0;
                for (std::size_t k = 0; k < f.series->size(); ++k) {
                    auto file = f.series->openStep(k);
                    pv::ExtractResult r = pv::extractContainer(*file, eo, 0, file->info().lattice.dims[2] - 1);
                    pv::keepSwirling(r.lines, s.render.minSwirl);
                    pv::assignTracks(prev, r.lines, f.series->lattice(), next);
                    prev = r.lines;
                    steps.emplace_back(f.series->axis().times()[k], std::move(r));
                }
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
