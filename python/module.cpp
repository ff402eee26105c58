// The `pvcast` Python module: extraction, rendering and conversion over the same libraries as the CLI.
#include <pybind11/pybind11.h>

#include "core/error.h"
#include "py_interrupt.h"

namespace pvpy {
namespace py = pybind11;
void defineExtract(py::module_& m);
void defineRender(py::module_& m);
void defineConvert(py::module_& m);
void defineParameters(py::module_& m);
}  // namespace pvpy

PYBIND11_MODULE(pvcast, m) {
    m.doc() = "pvcast: parallel-vectors lines (vortex corelines, bifurcation lines) of flow fields";
    m.attr("__version__") = PV_VERSION;
    // What the CLI prints after "pvcast: error: " arrives as pvcast.Error, a ValueError, with the same text.
    pybind11::register_exception<pv::Error>(m, "Error", PyExc_ValueError);
    pvpy::defineInterrupts(m);  // after pvcast.Error: an interrupted call re-raises KeyboardInterrupt instead
    pvpy::defineExtract(m);
    pvpy::defineRender(m);
    pvpy::defineConvert(m);
    pvpy::defineParameters(m);
}
