// pvcast.extract and pvcast.Lines: the explicit lines of the CLI's `extract`, as NumPy arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "container/box_fields.h"
#include "core/extract.h"
#include "core/line_pieces.h"
#include "core/mask.h"
#include "core/output_formats.h"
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
    pv::FileRoles inputs;  // the files the lines were extracted from: write_vtk never replaces one
    py::array_t<double> points;
    py::array_t<std::int64_t> offsets;
    py::array_t<std::int32_t> cls;
    py::array_t<float> swirl, residual;
    py::array_t<bool> closed;

    explicit Lines(pv::ExtractResult r) : result(std::move(r)) {
        std::size_t n = 0;
        for (const auto& l : result.lines) n += l.points.size();
        const std::size_t L = result.lines.size();
        points = py::array_t<double>({py::ssize_t(n), py::ssize_t(3)});
        offsets = py::array_t<std::int64_t>(py::ssize_t(L + 1));
        cls = py::array_t<std::int32_t>(py::ssize_t(n));
        swirl = py::array_t<float>(py::ssize_t(n));
        residual = py::array_t<float>(py::ssize_t(n));
        closed = py::array_t<bool>(py::ssize_t(L));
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
    std::shared_ptr<const pv::PvbFile> file = f.file;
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
        .def_property_readonly("faces_tested", [](const Lines& l) { return l.result.facesTested; })
        .def_property_readonly("faces_kept", [](const Lines& l) { return l.result.facesKept; })
        .def_property_readonly("face_points", [](const Lines& l) { return l.result.facePoints; })
        .def("__len__", [](const Lines& l) { return l.result.lines.size(); })
        .def(
            "write_vtk",
            [](const Lines& l, const std::string& path) {
                pv::outputFormat("extract", path, "path");  // names the argument, not the CLI's -o
                l.inputs.checkWrite("write_vtk's path", path);
                ReleasedCall release;
                pv::writeLines(path, l.result);
            },
            py::arg("path"),
            "Writes the lines as `pvcast extract -o` does, atomically: legacy VTK polydata for a .vtk path, VTK XML "
            "PolyData for .vtp.")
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
                ReleasedCall release;
                r = extractInput(f, eo);
                pv::keepSwirling(r.lines, s.render.minSwirl);
            }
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
Keywords, as `pvcast extract` takes them (the flags with '_' for '-'):
)" + keywordDoc(pv::kCmdExtract, KeywordSet::All))
            .c_str());
}

}  // namespace pvpy
