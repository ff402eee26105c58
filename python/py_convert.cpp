// pvcast.convert and pvcast.generate: the CLI's convert (arrays streamed in place) and its analytic data sets.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "converter/convert.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/generators.h"
#include "input/scene.h"
#include "py_input.h"

namespace pvpy {

void defineConvert(py::module_& m) {
    m.def(
        "convert",
        [](const py::object& v, const std::string& output, const py::object& spacing, const py::object& origin,
           const py::object& w, double radius, const std::string& nan, int level, const py::object& dims, double time,
           const std::string& array, bool progress) {
            if (nan != "refuse" && nan != "zero") throw pv::Error("nan must be refuse or zero, got '" + nan + "'");
            FieldInput f = fieldInput(v, {spacing, origin, w, dims, py::none(), array});
            if (f.kind == FieldInput::Opened || f.series) throw pv::Error("convert needs a field, not an opened container");
            f.in.time = time;  // the tornado's parameter
            pv::ConvertOptions o;
            if (f.kind == FieldInput::Name) {
                o = pv::convertOptions(f.in, radius);
            } else {
                o.w = f.wChoice;
                o.openW = f.openW();
                o.radius = radius;
                o.provenance = "input: NumPy array\n";
            }
            o.nanToZero = nan == "zero";
            o.zstdLevel = level;
            o.progress = progress;
            pv::ConvertStats st;
            {
                py::gil_scoped_release release;
                { pv::AtomicFile probe(output); }  // fail before any long work when the output cannot be written
                st = pv::convertToPvb(f.openV(), output, o);
            }
            py::dict d;
            d["leaves"] = st.leaves;
            d["active_leaves"] = st.activeLeaves;
            d["active_fraction"] = st.activeFraction;
            d["non_finite"] = st.nonFinite;
            d["input_bytes"] = st.inputBytes;
            d["seconds"] = st.totalSeconds;
            return d;
        },
        py::arg("v"), py::arg("output"), py::kw_only(), py::arg("spacing") = py::none(), py::arg("origin") = py::none(),
        py::arg("w") = py::none(), py::arg("radius") = 0.0, py::arg("nan") = "refuse", py::arg("level") = 3,
        py::arg("dims") = py::none(), py::arg("time") = 0.0, py::arg("array") = "", py::arg("progress") = false,
        R"(Converts v into a .pvb container, as `pvcast convert` does (radius, nan and level as its --radius, --nan,
--level). An array is streamed slab by slab out of its own memory: no copy of it is made. Returns statistics.)");

    m.def(
        "generate",
        [](const std::string& name, const py::object& dims, double time) {
            pv::Dims d{0, 0, 0};
            if (!dims.is_none()) {
                pv::Vec3d x = vec3(dims, "dims");
                for (double c : x)
                    if (c != double(int(c)) || c < 1) throw pv::Error("dims must be three positive integers");
                d = {int(x[0]), int(x[1]), int(x[2])};
            }
            if (!pv::findGenerator(name)) throw pv::Error("unknown data set '" + name + "'");
            auto* g = new pv::Grid(pv::generate(name, d, time));
            py::capsule owner(g, [](void* p) { delete static_cast<pv::Grid*>(p); });
            const pv::Lattice L = g->lattice;
            py::array_t<float> v({py::ssize_t(L.dims[2]), py::ssize_t(L.dims[1]), py::ssize_t(L.dims[0]), py::ssize_t(3)},
                                 g->data.data(), owner);
            return py::make_tuple(v, py::make_tuple(L.spacing[0], L.spacing[1], L.spacing[2]),
                                  py::make_tuple(L.origin[0], L.origin[1], L.origin[2]));
        },
        py::arg("name"), py::kw_only(), py::arg("dims") = py::none(), py::arg("time") = 0.0,
        "An analytic data set (as `pvcast generate`): (v (nz, ny, nx, 3) float32, spacing, origin).");
}

}  // namespace pvpy
