// fieldInput: NumPy arrays become in-place MemoryVolume readers after shape, dtype and geometry checks.
#include "py_input.h"

#include <sstream>

#include "core/error.h"
#include "core/generators.h"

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

pv::Vec3d vec3(const py::object& o, const char* what) {
    try {
        auto s = o.cast<py::sequence>();
        if (py::len(s) == 3) return {s[0].cast<double>(), s[1].cast<double>(), s[2].cast<double>()};
    } catch (const py::cast_error&) {
    }
    throw pv::Error(std::string(what) + " must be three numbers (x, y, z); got " + std::string(py::repr(o)));
}

pv::Lattice arrayLattice(const py::array& a, const py::object& spacing, const py::object& origin) {
    pv::Lattice L;
    L.dims = {int(a.shape(2)), int(a.shape(1)), int(a.shape(0))};
    L.spacing = spacing.is_none() ? pv::Vec3d{1, 1, 1} : vec3(spacing, "spacing");
    L.origin = origin.is_none() ? pv::Vec3d{0, 0, 0} : vec3(origin, "origin");
    return L;
}

pv::ReaderFactory FieldInput::openV() const {
    if (kind == Name) return pv::inputFactory(in, false);
    pv::MemoryVolume m = v;
    return [m] { return pv::openMemoryVolume(m); };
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

FieldInput fieldInput(const py::object& v, const FieldArgs& args) {
    FieldInput f;
    if (!args.time.is_none()) {
        try {
            f.time = args.time.cast<double>();
        } catch (const py::cast_error&) {
            throw pv::Error("time must be a number; got " + std::string(py::repr(args.time)));
        }
    }
    if (py::isinstance<Container>(v)) {
        const Container& c = v.cast<const Container&>();
        f.kind = FieldInput::Opened;
        f.file = c.file;
        f.series = c.series;
        return f;
    }
    if (py::isinstance<py::str>(v)) {
        f.kind = FieldInput::Name;
        f.in.input = v.cast<std::string>();
        if (!args.w.is_none()) {
            if (!py::isinstance<py::str>(args.w))
                throw pv::Error("w must be 'a', 'b', 'Da' or a file name when v names a data set or file");
            f.in.w = args.w.cast<std::string>();
        }
        if (!args.dims.is_none()) {
            pv::Vec3d d = vec3(args.dims, "dims");
            for (double x : d)
                if (x != double(int(x)) || x < 1) throw pv::Error("dims must be three positive integers");
            f.in.dims = {int(d[0]), int(d[1]), int(d[2])};
        }
        if (!args.spacing.is_none()) f.in.spacing = vec3(args.spacing, "spacing");
        if (!args.origin.is_none()) f.in.origin = vec3(args.origin, "origin");
        if (f.time) f.in.time = *f.time, f.in.timeGiven = true;
        f.in.array = args.array;
        f.wChoice = pv::WChoice::parse(f.in.w);
        if (!pv::findGenerator(f.in.input) && pv::isPvbSeries(f.in.input))
            f.series = std::make_shared<const pv::PvbSeries>(f.in.input);
        else pv::checkTimeAllowed(f.in);
        return f;
    }
    if (f.time) throw pv::Error("time picks a step of a time series (a series container); an array is a single field");
    py::array a = vectorArray(v, "v");
    const pv::Lattice L = arrayLattice(a, args.spacing, args.origin);
    f.keepV = a;
    f.v = volumeOf(a, L, "v");
    if (args.w.is_none() || py::isinstance<py::str>(args.w)) {
        const std::string w = args.w.is_none() ? "a" : args.w.cast<std::string>();
        if (w == "Da")
            throw pv::Error("w = Da needs a time series (a series container): an array holds one time, so dv/dt is not known");
        if (w != "a" && w != "b") throw pv::Error("w must be 'a', 'b' or an array shaped like v; got '" + w + "'");
        f.wChoice = pv::WChoice::parse(w);
        return f;
    }
    py::array wa = vectorArray(args.w, "w");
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
