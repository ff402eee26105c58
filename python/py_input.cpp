// fieldInput: NumPy arrays become in-place MemoryVolume readers after shape, dtype and geometry checks.
#include "py_input.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "converter/fluid_mask.h"
#include "core/error.h"
#include "core/generators.h"
#include "input/params.h"

namespace pvpy {

namespace {

std::string shapeText(const py::array& a) {
    std::ostringstream s;
    s << "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) s << (d ? ", " : "") << a.shape(d);
    s << (a.ndim() == 1 ? ",)" : ")");
    return s.str();
}

std::string typeName(const py::handle& o) { return py::str(py::type::handle_of(o).attr("__name__")); }

// The sample type of a float32 or float64 array; anything else is refused by name.
pv::SampleType sampleType(const py::array& a, const char* what) {
    if (a.dtype().is(py::dtype::of<float>())) return pv::SampleType::Float32;
    if (a.dtype().is(py::dtype::of<double>())) return pv::SampleType::Float64;
    throw pv::Error(std::string(what) + " must hold float32 or float64 values; got " +
                    std::string(py::str(a.dtype())));
}

// An (nz, ny, nx, 3) float array as the reader sees it: no copy, any strides.
pv::MemoryVolume volumeOf(const py::array& a, const pv::Lattice& L, const char* what) {
    pv::MemoryVolume m;
    m.data = a.data();
    m.type = sampleType(a, what);
    m.lattice = L;
    m.components = 3;
    for (int d = 0; d < 4; ++d) m.strides[std::size_t(d)] = std::int64_t(a.strides(d));
    m.name = what;
    return m;
}

py::array vectorArray(const py::object& o, const char* what) {
    if (!py::isinstance<py::array>(o))
        throw pv::Error(std::string(what) + " must be a NumPy array shaped (nz, ny, nx, 3); got " + typeName(o));
    py::array a = py::reinterpret_borrow<py::array>(o);
    if (a.ndim() != 4 || a.shape(3) != 3)
        throw pv::Error(std::string(what) + " must be shaped (nz, ny, nx, 3); got " + shapeText(a));
    return a;
}

}  // namespace

py::object takeArrayW(py::kwargs& kw) {
    if (!kw.contains("w")) return py::none();
    py::object w = kw["w"];
    if (w.is_none() || py::isinstance<py::str>(w) || py::hasattr(w, "__fspath__")) return py::none();
    PyDict_DelItemString(kw.ptr(), "w");
    return w;
}

py::object takeArrayMask(py::kwargs& kw) {
    if (!kw.contains("mask_array")) return py::none();
    py::object m = kw["mask_array"];
    if (m.is_none() || py::isinstance<py::str>(m) || py::hasattr(m, "__fspath__")) return py::none();
    PyDict_DelItemString(kw.ptr(), "mask_array");
    return m;
}

pv::ReaderFactory FieldInput::openV() const {
    if (kind == Name) return pv::inputFactory(in, timeSeries);
    pv::MemoryVolume m = v;
    if (!keepMask || keepMask.is_none()) return [m] { return pv::openMemoryVolume(m); };
    pv::MemoryVolume k = mask;
    return [m, k] {
        return pv::withFluidMask(pv::openMemoryVolume(m), pv::openMemoryVolume(k), false, pv::FluidRule::NonZero,
                                 "mask_array");
    };
}

pv::FileRoles FieldInput::roles() const {
    pv::FileRoles r;
    if (kind == Name) pv::addInputRoles(r, in, false);
    if (kind == Opened) r.input("the container", filePath);
    return r;
}

pv::ReaderFactory FieldInput::openW() const {
    if (kind != Array || wChoice.kind != pv::WChoice::File) return nullptr;
    pv::MemoryVolume m = w;
    return [m] { return pv::openMemoryVolume(m); };
}

std::shared_ptr<const pv::PvbFile> selectedContainer(const FieldInput& f) {
    if (!f.series) {
        if (f.time && f.file) throw pv::Error("time picks a step of a time series; this container is a single field");
        return f.file;
    }
    return f.series->openStep(f.time ? f.series->axis().nearest(*f.time) : 0);
}

FieldInput fieldInput(const py::object& v, const pv::Settings& s, const py::object& wArray, const py::object& maskArray) {
    FieldInput f;
    if (s.in.timeGiven) f.time = s.in.time;
    f.nanAsSolid = s.in.nanAsSolid;
    if (py::isinstance<Container>(v)) {
        const Container& c = v.cast<const Container&>();
        f.kind = FieldInput::Opened;
        f.file = c.file;
        f.series = c.series;
        f.filePath = c.path;
        return f;
    }
    if (py::isinstance<py::str>(v) || py::hasattr(v, "__fspath__")) {
        if (!wArray.is_none()) throw pv::Error("w must be 'a', 'b' or a file name when v names a data set or file");
        if (!maskArray.is_none())
            throw pv::Error("mask_array must name an array, grid or file (as --mask-array) when v names a data set or file");
        f.kind = FieldInput::Name;
        f.in = s.in;
        f.in.input = py::isinstance<py::str>(v) ? v.cast<std::string>() : std::string(py::str(v.attr("__fspath__")()));
        f.timeSeries = s.timeSeries;
        f.wChoice = pv::WChoice::parse(f.in.w);
        if (!pv::findGenerator(f.in.input) && pv::isPvbSeries(f.in.input))
            f.series = std::make_shared<const pv::PvbSeries>(f.in.input);
        else
            pv::checkTimeAllowed(f.in);
        return f;
    }
    if (s.in.timeGiven) throw pv::Error("time picks a step of a time series (a series container); an array is a single field");
    // An array brings its own values and shape: what only a name or file needs is refused, not ignored.
    const pv::Settings defaults;
    for (const pv::Param& p : pv::paramTable())
        if (p.group == pv::ParamGroup::Input && (p.fronts & pv::kFrontPython) && p.name != "spacing" &&
            p.name != "origin" && p.name != "w" && p.name != "nan-as-solid" && p.get(s) != p.get(defaults))
            throw pv::Error(p.pythonName() + " applies to a data set or file name, not to an array");
    py::array a = vectorArray(v, "v");
    // Lattice axes are ints: a larger axis (a broadcast array can claim any size) must not wrap to a small or
    // negative one.
    constexpr py::ssize_t kMaxAxis = std::numeric_limits<int>::max();
    for (int d = 0; d < 3; ++d)
        if (a.shape(d) > kMaxAxis)
            throw pv::Error("an array shaped " + shapeText(a) + " has " + std::to_string(a.shape(d)) + " nodes along axis " +
                            std::to_string(d) + "; a lattice holds at most " + std::to_string(kMaxAxis) + " per axis");
    pv::Lattice L;
    L.dims = {int(a.shape(2)), int(a.shape(1)), int(a.shape(0))};
    L.spacing = s.in.spacing;
    L.origin = s.in.origin;
    f.keepV = a;
    f.v = volumeOf(a, L, "v");
    if (!maskArray.is_none()) {
        if (!py::isinstance<py::array>(maskArray))
            throw pv::Error("mask_array must be a NumPy array shaped (nz, ny, nx) when v is an array; got " + typeName(maskArray));
        // A float32 copy, a float per node: the mask may come as bool, integers or floats.
        py::array_t<float, py::array::c_style | py::array::forcecast> mk(py::reinterpret_borrow<py::array>(maskArray));
        if (mk.ndim() != 3 || mk.shape(0) != a.shape(0) || mk.shape(1) != a.shape(1) || mk.shape(2) != a.shape(2))
            throw pv::Error("mask_array must be shaped (nz, ny, nx) like v " + shapeText(a) + "; got " + shapeText(mk));
        f.keepMask = mk;
        f.mask.data = mk.data();
        f.mask.type = pv::SampleType::Float32;
        f.mask.lattice = L;
        f.mask.components = 1;
        f.mask.strides = {std::int64_t(mk.strides(0)), std::int64_t(mk.strides(1)), std::int64_t(mk.strides(2)), 4};
        f.mask.name = "mask_array";
    }
    if (wArray.is_none()) {
        if (s.in.w == "Da")
            throw pv::Error("w = Da needs a time series (a series container): an array holds one time, so dv/dt is not known");
        if (s.in.w != "a" && s.in.w != "b" && s.in.w != "liutex")
            throw pv::Error("w must be 'a', 'b', 'liutex' or an array shaped like v; got '" + s.in.w.substr(0, 40) + "'");
        f.wChoice = pv::WChoice::parse(s.in.w);
        return f;
    }
    py::array wa = vectorArray(wArray, "w");
    for (int d = 0; d < 4; ++d)
        if (wa.shape(d) != a.shape(d))
            throw pv::Error("w must be shaped like v " + shapeText(a) + "; got " + shapeText(wa));
    f.keepW = wa;
    f.w = volumeOf(wa, L, "w");
    f.wChoice.kind = pv::WChoice::File;
    f.wChoice.path = "w";
    return f;
}

}  // namespace pvpy
