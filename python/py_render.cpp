// pvcast.open, pvcast.Renderer and pvcast.render: frames through the frame API, returned as (H, W, 4) uint8 arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <utility>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "core/generators.h"
#include "core/output_formats.h"
#include "input/scene.h"
#include "py_input.h"
#include "py_params.h"
#include "render/frame_renderer.h"
#include "render/png_write.h"

namespace pvpy {

namespace {

// An (H, W, 4) image's bytes for write_png: uint8 as is, other integers when every value is 0..255; floats and
// values outside 0..255 are refused (NumPy's cast would wrap 300.7 to 44). Returns (W, H).
std::pair<int, int> rgbaBytes(const py::object& image, std::vector<std::uint8_t>& rgba) {
    if (!py::isinstance<py::array>(image)) throw pv::Error("write_png needs an (H, W, 4) uint8 NumPy array; got " +
                                                           std::string(py::str(py::type::handle_of(image).attr("__name__"))));
    const py::array a = py::reinterpret_borrow<py::array>(image);
    if (a.ndim() != 3 || a.shape(2) != 4) throw pv::Error("write_png needs an (H, W, 4) uint8 image");
    constexpr py::ssize_t kMaxSide = 1000000;  // libpng's own default limit on a side
    if (a.shape(0) < 1 || a.shape(1) < 1 || a.shape(0) > kMaxSide || a.shape(1) > kMaxSide)
        throw pv::Error("write_png needs an image of 1 to 1000000 pixels per side");
    const char kind = a.dtype().kind();
    if (kind != 'u' && kind != 'i' && kind != 'b')
        throw pv::Error("write_png needs uint8 values (0..255); got " + std::string(py::str(a.dtype())) +
                        " (for floats in [0, 1]: (image * 255).round().clip(0, 255).astype(numpy.uint8))");
    if (a.dtype().is(py::dtype::of<std::uint8_t>())) {
        const auto bytes = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(a);
        rgba.assign(bytes.data(), bytes.data() + bytes.size());
        return {int(a.shape(1)), int(a.shape(0))};
    }
    const auto wide = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
    if (!wide) throw pv::Error("write_png could not read the image's values");
    rgba.resize(std::size_t(wide.size()));
    const std::int64_t* p = wide.data();
    for (std::size_t i = 0; i < rgba.size(); ++i) {
        if (p[i] < 0 || p[i] > 255)
            throw pv::Error("write_png needs values from 0 to 255; the image holds " + std::to_string(p[i]));
        rgba[i] = std::uint8_t(p[i]);
    }
    return {int(a.shape(1)), int(a.shape(0))};
}

// The frame's image as a NumPy array that owns the frame's bytes (moved, not copied).
py::array_t<std::uint8_t> imageArray(pv::Image&& img) {
    auto* bytes = new std::vector<std::uint8_t>(std::move(img.rgba));
    py::capsule owner(bytes, [](void* p) { delete static_cast<std::vector<std::uint8_t>*>(p); });
    return py::array_t<std::uint8_t>({py::ssize_t(img.height), py::ssize_t(img.width), py::ssize_t(4)},
                                     bytes->data(), owner);
}

pv::Scene sceneOf(const FieldInput& f, bool progress) {
    if (f.kind == FieldInput::Opened && f.series) return pv::seriesScene(f.series);
    if (f.kind == FieldInput::Opened) {
        pv::Scene s;
        s.container = f.file;
        return s;
    }
    if (f.kind == FieldInput::Name) return pv::openScene(f.in, false, progress);
    return pv::readerScene(f.openV(), "v", f.wChoice, f.openW(), progress, f.nanAsSolid);
}

// A renderer session: what the first frame made resident stays for the next (FrameRenderer), so a notebook that
// moves the camera pays for loading and decoding once.
class Renderer {
public:
    Renderer(const py::object& v, const pv::Settings& s, const py::object& wArray, const py::object& maskArray,
             const pv::RendererOptions& o)
        : input_(fieldInput(v, s, wArray, maskArray)) {
        pv::Scene scene = sceneOf(input_, o.progress);
        // A frame's notes (the CLI's, e.g. a criterion below the container's), kept until the GIL is back, then
        // warned; the backend's choice at construction stays as silent as before.
        pv::RendererOptions withNotes = o;
        withNotes.note = [this](const std::string& n) { notes_.push_back(n); };
        ReleasedCall release;
        renderer_ = std::make_unique<pv::FrameRenderer>(std::move(scene), withNotes);
        notes_.clear();
    }

    // A frame without a time of its own shows the step of the time the session was opened with (a series).
    py::array_t<std::uint8_t> render(pv::RenderOptions ro) {
        if (!ro.time && renderer_->times() && input_.time) ro.time = input_.time;
        // A data set's time made its field (as the CLI's frameOptions drops it); another time there is refused below.
        if (!renderer_->times() && ro.time && input_.time && *ro.time == *input_.time && input_.kind == FieldInput::Name &&
            pv::findGenerator(input_.in.input))
            ro.time.reset();
        pv::Frame f;
        {
            ReleasedCall release;
            f = renderer_->render(ro);
        }
        stats_ = f.stats;
        std::vector<std::string> notes;
        notes.swap(notes_);
        for (const std::string& n : notes)
            if (PyErr_WarnEx(PyExc_UserWarning, n.c_str(), 1) != 0) throw py::error_already_set();
        return imageArray(std::move(f.image));
    }

    py::dict stats() const {
        py::dict d;
        d["backend"] = stats_.backend;
        d["device"] = stats_.device;
        d["driver"] = stats_.driver;
        d["threads"] = stats_.threads;
        d["seconds"] = stats_.work.seconds;
        d["samples"] = stats_.work.samples;
        d["seeds"] = stats_.work.seeds;
        d["hits"] = stats_.work.hits;
        d["prepare_seconds"] = stats_.prepareSeconds;
        d["paged"] = stats_.paging.paged;
        d["passes"] = stats_.paging.passes;
        d["bricks_loaded"] = stats_.paging.loaded;
        return d;
    }

    const pv::FrameRenderer& frames() const { return *renderer_; }

private:
    FieldInput input_;  // owns the arrays the scene reads
    std::vector<std::string> notes_;
    std::unique_ptr<pv::FrameRenderer> renderer_;
    pv::FrameStats stats_;
};

// The keywords of a Renderer (the field, its w, the backend) and of its frames, apart or together.
pv::Settings sessionSettings(py::kwargs& kw, py::object& wArray, py::object& maskArray, KeywordSet set,
                             const char* function) {
    pv::Settings s;
    wArray = takeArrayW(kw);
    maskArray = takeArrayMask(kw);
    applyKeywords(s, kw, pv::kCmdRender, set, function);
    return s;
}

}  // namespace

void defineRender(py::module_& m) {
    py::class_<Container>(m, "Container", "An opened .pvb container (pvcast.open), or a time series of them.")
        .def_property_readonly("path", [](const Container& c) { return c.path; })
        .def_property_readonly("times", [](const Container& c) {
            return c.series ? py::tuple(py::cast(c.series->axis().times())) : py::tuple();
        }, "a series' stored times, one per step (empty for a single container)")
        .def_property_readonly("steps", [](const Container& c) { return c.series ? c.series->size() : std::size_t(1); })
        .def("step_path", [](const Container& c, std::size_t k) {
            if (!c.series) throw pv::Error("step_path: this container is a single field");
            if (k >= c.series->size()) throw pv::Error("step_path: the series has " + std::to_string(c.series->size()) + " steps");
            return c.series->stepPath(k);
        }, py::arg("k"), "the file of step k's container")
        .def_property_readonly("dims", [](const Container& c) {
            const auto& d = c.file->info().lattice.dims;
            return py::make_tuple(d[0], d[1], d[2]);
        })
        .def_property_readonly("spacing", [](const Container& c) {
            const auto& s = c.file->info().lattice.spacing;
            return py::make_tuple(s[0], s[1], s[2]);
        })
        .def_property_readonly("origin", [](const Container& c) {
            const auto& o = c.file->info().lattice.origin;
            return py::make_tuple(o[0], o[1], o[2]);
        })
        .def_property_readonly("radius", [](const Container& c) { return c.file->info().radius; })
        .def_property_readonly("leaves", [](const Container& c) { return c.file->leafCount(); })
        .def_property_readonly("file_bytes", [](const Container& c) { return c.file->fileBytes(); })
        .def_property_readonly("provenance", [](const Container& c) { return c.file->info().provenance; })
        .def("__repr__", [](const Container& c) { return "<pvcast.Container '" + c.path + "'>"; });

    m.def(
        "open",
        [](const std::string& path) {
            ReleasedCall release;
            if (pv::isPvbSeries(path)) {
                auto series = std::make_shared<const pv::PvbSeries>(path);
                return Container{series->openStep(0), series, path};
            }
            return Container{std::make_shared<const pv::PvbFile>(path), nullptr, path};
        },
        py::arg("path"), "Opens a .pvb container, or a series index (then .times lists its steps, and time= picks one): "
                         "its mask is read now, its bricks when a frame or extract needs them.");

    const std::string sessionDoc = keywordDoc(pv::kCmdRender, KeywordSet::Session);
    const std::string frameDoc = keywordDoc(pv::kCmdRender, KeywordSet::Frame);
    py::class_<Renderer>(m, "Renderer", (R"(A rendering session over one field (as pvcast.render takes it): frames
after the first reuse what is resident (fields, mask, decoded bricks, the pager's pool).
Keywords, as `pvcast render` takes them (the flags with '_' for '-'):
)" + sessionDoc).c_str())
        .def(py::init([](const py::object& v, py::kwargs kw) {
                 py::object wArray, maskArray;
                 const pv::Settings s = sessionSettings(kw, wArray, maskArray, KeywordSet::Session, "Renderer");
                 return std::make_unique<Renderer>(v, s, wArray, maskArray, pv::rendererOptions(s));
             }),
             py::arg("v"))
        .def(
            "render",
            [](Renderer& r, py::kwargs kw) {
                pv::Settings s;
                applyKeywords(s, kw, pv::kCmdRender, KeywordSet::Frame, "render");
                return r.render(pv::frameOptions(s));
            },
            ("One frame as an (H, W, 4) uint8 array, the pixels `pvcast render` writes.\nKeywords:\n" + frameDoc).c_str())
        .def_property_readonly("stats", &Renderer::stats, "What the last frame did (backend, device, seconds, ...).")
        .def_property_readonly("times", [](const Renderer& r) {
            return r.frames().times() ? py::tuple(py::cast(r.frames().times()->times())) : py::tuple();
        }, "a series' stored times (empty for a single field)")
        .def_property_readonly("backend", [](const Renderer& r) { return r.frames().backend(); })
        .def_property_readonly("device", [](const Renderer& r) { return r.frames().deviceName(); });

    m.def(
        "render",
        [](const py::object& v, py::kwargs kw) {
            py::object wArray, maskArray;
            const pv::Settings s = sessionSettings(kw, wArray, maskArray, KeywordSet::All, "render");
            const pv::RenderOptions frame = pv::frameOptions(s);
            Renderer r(v, s, wArray, maskArray, pv::rendererOptions(s));
            return r.render(frame);
        },
        py::arg("v"),
        (R"(One frame of v (an array, a name or a Container, as pvcast.extract takes it) as an (H, W, 4) uint8 array,
equal to the PNG `pvcast render` writes with the same options. A Container is paged out of core within
vram_budget MiB (0: the backend's default), as the CLI's --vram-budget. w: also a second array shaped like v;
mask_array: also an array (nz, ny, nx) whose nonzero nodes hold flow.
Keywords, as `pvcast render` takes them (the flags with '_' for '-'):
)" + sessionDoc + frameDoc)
            .c_str());

    m.def(
        "read_png",
        [](const std::string& path) {
            int w = 0, h = 0;
            std::vector<std::uint8_t> rgba;
            {
                ReleasedCall release;
                rgba = pv::readPng(path, w, h);
            }
            pv::Image img;
            img.width = w;
            img.height = h;
            img.rgba = std::move(rgba);
            return imageArray(std::move(img));
        },
        py::arg("path"), "Reads a PNG as an (H, W, 4) uint8 array.");
    m.def(
        "write_png",
        [](const std::string& path, const py::object& image) {
            std::vector<std::uint8_t> rgba;
            const auto [w, h] = rgbaBytes(image, rgba);
            pv::outputFormat("render", path, "path");
            ReleasedCall release;
            pv::writePng(path, w, h, rgba);
        },
        py::arg("path"), py::arg("image"),
        R"(Writes an (H, W, 4) image as the CLI writes its PNG (atomically). The image holds uint8 values, or integers
from 0 to 255; floats are refused (is 1.0 white, or 255?), as is any value outside 0..255, instead of wrapping.)");
}

}  // namespace pvpy
