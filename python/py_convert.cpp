// pvcast.convert and pvcast.generate: the CLI's convert (arrays streamed in place) and its analytic data sets.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>

#include "converter/convert.h"
#include "converter/series_convert.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/output_formats.h"
#include "core/generators.h"
#include "input/convert_input.h"
#include "input/pair_source.h"
#include "py_input.h"
#include "py_params.h"

namespace pvpy {

void defineConvert(py::module_& m) {
    m.def(
        "convert",
        [](const py::object& v, const std::string& output, py::kwargs kw) {
            pv::Settings s;
            const py::object wArray = takeArrayW(kw), maskArray = takeArrayMask(kw);
            applyKeywords(s, kw, pv::kCmdConvert, KeywordSet::All, "convert");
            FieldInput f = fieldInput(v, s, wArray, maskArray);
            if (f.kind == FieldInput::Opened) throw pv::Error("convert needs a field, not an opened container");
            const pv::ConvertParams p = pv::convertParams(s);
            // The converter streams v: a pair made from the whole field (observer, Liutex) is made first.
            pv::ConvertSource src;
            if (f.kind == FieldInput::Name) {
                src = pv::convertSource(f.in, false, p);
            } else if (f.wChoice.kind == pv::WChoice::Liutex) {
                const pv::PairSource pair = pv::liutexSource(f.openV(), "NumPy array");
                src.openV = pair.openV;
                src.options = pv::convertOptions(pair.w, pair.openW, "NumPy array", p);
            } else {
                src.openV = f.openV();
                src.options = pv::convertOptions(f.wChoice, f.openW(), "NumPy array", p);
            }
            const pv::ConvertOptions& o = src.options;
            // Roles first, as the CLI: an output naming the input is refused as that, whatever its format.
            f.roles().output("output", output);  // never onto the input or its w file
            const pv::OutputFormat format = pv::outputFormat("convert", output, "output");
            if (f.kind == FieldInput::Name && f.in.series) {  // a series: one container per snapshot and the index
                if (f.time) throw pv::Error("time picks a step to show; a series converts all of its steps");
                if (format != pv::OutputFormat::Pvb) throw pv::Error("output: a series converts into a .pvb index");
                pv::SeriesConvertStats st;
                {
                    ReleasedCall release;
                    st = pv::convertSeries(pv::inputFrames(f.in), pv::readerOptions(f.in), output, o);
                }
                py::dict d;
                d["steps"] = st.steps;
                d["converted"] = st.converted;
                d["kept"] = st.reused;
                d["bytes"] = st.bytes;
                d["seconds"] = st.seconds;
                return d;
            }
            if (format != pv::OutputFormat::Pvb) {  // the velocity alone, densely (as convert -o x.nrrd)
                double t;
                {
                    ReleasedCall release;
                    const std::string name = f.kind == FieldInput::Name ? f.in.input : "NumPy array";
                    if (f.kind == FieldInput::Name && pv::transformsPair(f.in))
                        throw pv::Error("output: observer and w = liutex make a pair of their own, which only a .pvb "
                                        "container keeps");
                    t = pv::writeVelocitySnapshot(f.openV(), name, output);
                }
                py::dict d;
                d["time"] = std::isnan(t) ? py::object(py::none()) : py::object(py::float_(t));
                return d;
            }
            pv::ConvertStats st;
            {
                ReleasedCall release;
                { pv::AtomicFile probe(output); }  // fail before any long work when the output cannot be written
                st = pv::convertToPvb(src.openV, output, o);
            }
            py::dict d;
            d["leaves"] = st.leaves;
            d["active_leaves"] = st.activeLeaves;
            d["active_fraction"] = st.activeFraction;
            d["non_finite"] = st.nonFinite;
            d["solid_nodes"] = st.solidNodes;
            d["solid_cells"] = st.solidCells;
            d["dropped_cells"] = st.droppedCells;
            d["input_bytes"] = st.inputBytes;
            d["seconds"] = st.totalSeconds;
            return d;
        },
        py::arg("v"), py::arg("output"),
        (R"(Converts v into a .pvb container, as `pvcast convert` does. An array is streamed slab by slab out of its
own memory: no copy of it is made. w: also a second array shaped like v. With series=True, v names 3D snapshots and
output is a series index (as `pvcast convert --series`). An output ending in .nrrd or .nhdr gets v alone, densely (a
Gerris snapshot's time kept), as `pvcast convert -o x.nrrd`. Returns statistics.
Keywords, as `pvcast convert` takes them (the flags with '_' for '-'):
)" + keywordDoc(pv::kCmdConvert, KeywordSet::All))
            .c_str());

    m.def(
        "generate",
        [](const std::string& name, py::kwargs kw) {
            pv::Settings s;
            applyKeywords(s, kw, pv::kCmdGenerate, KeywordSet::All, "generate");
            if (!pv::findGenerator(name)) throw pv::Error("unknown data set '" + name + "'");
            auto* g = new pv::Grid(pv::generate(name, s.in.dims, s.in.time));
            py::capsule owner(g, [](void* p) { delete static_cast<pv::Grid*>(p); });
            const pv::Lattice L = g->lattice;
            py::array_t<float> v({py::ssize_t(L.dims[2]), py::ssize_t(L.dims[1]), py::ssize_t(L.dims[0]), py::ssize_t(3)},
                                 g->data.data(), owner);
            return py::make_tuple(v, py::make_tuple(L.spacing[0], L.spacing[1], L.spacing[2]),
                                  py::make_tuple(L.origin[0], L.origin[1], L.origin[2]));
        },
        py::arg("name"),
        ("An analytic data set (as `pvcast generate`): (v (nz, ny, nx, 3) float32, spacing, origin).\nKeywords:\n" +
         keywordDoc(pv::kCmdGenerate, KeywordSet::All))
            .c_str());
}

}  // namespace pvpy
