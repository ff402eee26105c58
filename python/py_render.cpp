// pvcast.open, pvcast.Renderer and pvcast.render: frames through the frame API, returned as (H, W, 4) uint8 arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "input/scene.h"
#include "py_input.h"
#include "render/camera_file.h"
#include "render/frame_renderer.h"
#include "render/png_write.h"

namespace pvpy {

namespace {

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
    return pv::readerScene(f.openV(), "v", f.wChoice, f.openW(), progress);
}

// A renderer session: what the first frame made resident stays for the next (FrameRenderer), so a notebook that
// moves the camera pays for loading and decoding once.
class Renderer {
public:
    Renderer(const py::object& v, const FieldArgs& args, const pv::RendererOptions& o) : input_(fieldInput(v, args)) {
        pv::Scene scene = sceneOf(input_, o.progress);
        py::gil_scoped_release release;
        renderer_ = std::make_unique<pv::FrameRenderer>(std::move(scene), o);
    }

    // `time`: the frame's step of a series (the nearest stored); without one, the time the session was opened with.
    py::array_t<std::uint8_t> render(pv::RenderOptions ro, const py::object& time = py::none()) {
        if (!time.is_none()) ro.time = time.cast<double>();
        else if (renderer_->times() && input_.time) ro.time = input_.time;
        pv::Frame f;
        {
            py::gil_scoped_release release;
            f = renderer_->render(ro);
        }
        stats_ = f.stats;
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
    std::unique_ptr<pv::FrameRenderer> renderer_;
    pv::FrameStats stats_;
};

int skipMode(const std::string& s) {
    if (s == "none") return pvk::PV_SKIP_NONE;
    if (s == "mask") return pvk::PV_SKIP_MASK;
    if (s == "hdda") return pvk::PV_SKIP_HDDA;
    throw pv::Error("skip must be none, mask or hdda, got '" + s + "'");
}

// The frame keywords of Renderer.render and render, as the CLI's render flags give them.
struct FrameArgs {
    int width, height;
    py::object position, target, up, fov;
    double radius;
    py::object background;
    double minSwirl;
    int iterations;
    double step;
    std::string skip, tubes;
    bool dvr;
    double dvrOpacity;
    std::string dvrColormap, colorBy, colormap;
    py::object colorRange;
    std::string show;
    py::object camera;
};

pv::RenderOptions renderOptions(const FrameArgs& a) {
    pv::RenderOptions o;
    o.width = a.width;
    o.height = a.height;
    if (!a.camera.is_none()) {  // as the CLI's --camera, which excludes the other camera flags
        if (!a.position.is_none() || !a.target.is_none() || !a.up.is_none() || !a.fov.is_none())
            throw pv::Error("camera (a .pvcc file) excludes camera_position, camera_target, camera_up and fov");
        o.camera = pv::readPvcc(py::str(a.camera));
    } else {
        if (!a.position.is_none()) o.camera.position = vec3(a.position, "camera_position");
        if (!a.target.is_none()) o.camera.target = vec3(a.target, "camera_target");
        if (!a.up.is_none()) o.camera.up = vec3(a.up, "camera_up");
        if (!a.fov.is_none()) o.camera.fovDeg = a.fov.cast<double>();
    }
    o.radius = a.radius;
    o.background = vec3(a.background, "background");
    o.minSwirl = a.minSwirl;
    o.iterations = a.iterations;
    o.stepVoxels = a.step;
    o.skip = skipMode(a.skip);
    if (a.tubes != "cylinder" && a.tubes != "sphere")
        throw pv::Error("tubes must be cylinder or sphere, got '" + a.tubes + "'");
    o.spheres = a.tubes == "sphere";
    o.dvr = a.dvr;
    o.dvrOpacity = a.dvrOpacity;
    o.dvrColormap = pv::colormapId(a.dvrColormap);
    if (a.colorBy != "class" && a.colorBy != "swirl")
        throw pv::Error("color_by must be class or swirl, got '" + a.colorBy + "'");
    o.colorBy = a.colorBy == "swirl" ? pvk::PV_COLOR_SWIRL : pvk::PV_COLOR_CLASS;
    o.colormap = pv::colormapId(a.colormap);
    if (!a.colorRange.is_none()) {
        const auto r = a.colorRange.cast<std::vector<double>>();
        if (r.size() != 2 || !std::isfinite(r[0]) || !std::isfinite(r[1]) || !(r[1] > r[0]))
            throw pv::Error("color_range needs two finite numbers lo < hi");
        o.colorRange = std::array<double, 2>{r[0], r[1]};
    }
    try {
        pv::applyShowList(o, a.show);
    } catch (const pv::Error& e) {
        throw pv::Error(std::string("show ") + e.what());
    }
    o.quiet = true;
    return o;
}

pv::RendererOptions rendererOptions(const std::string& backend, const std::string& device, double vram, double cache,
                                    bool progress) {
    pv::RendererOptions o;
    o.backend = backend;
    o.device = device;
    o.vramBudgetMiB = vram;
    o.hostCacheMiB = cache;
    o.progress = progress;
    return o;
}

const pv::RenderOptions kFrame;        // the CLI's defaults, the keywords' defaults
const pv::RendererOptions kRenderer;

// The frame keywords of Renderer.render and render, in one place.
#define PV_FRAME_ARGS                                                                                                \
    py::arg("width") = kFrame.width, py::arg("height") = kFrame.height, py::arg("camera_position") = py::none(),   \
        py::arg("camera_target") = py::none(), py::arg("camera_up") = py::none(), py::arg("fov") = py::none(),      \
        py::arg("radius") = kFrame.radius,                                                                           \
        py::arg("background") = py::make_tuple(kFrame.background[0], kFrame.background[1], kFrame.background[2]),    \
        py::arg("min_swirl") = kFrame.minSwirl, py::arg("iterations") = kFrame.iterations,                          \
        py::arg("step") = kFrame.stepVoxels, py::arg("skip") = "hdda", py::arg("tubes") = "cylinder",               \
        py::arg("dvr") = kFrame.dvr, py::arg("dvr_opacity") = kFrame.dvrOpacity,                                    \
        py::arg("dvr_colormap") = pv::colormapName(kFrame.dvrColormap), py::arg("color_by") = "class",             \
        py::arg("colormap") = pv::colormapName(kFrame.colormap), py::arg("color_range") = py::none(),              \
        py::arg("show") = "cores,bifurcations", py::arg("camera") = py::none()
// The frame keywords as lambda parameters, and as the FrameArgs they fill.
#define PV_FRAME_PARAMS                                                                                              \
    int width, int height, const py::object &position, const py::object &target, const py::object &up,             \
        const py::object &fov, double radius, const py::object &background, double minSwirl, int iterations,       \
        double step, const std::string &skip, const std::string &tubes, bool dvr, double dvrOpacity,                \
        const std::string &dvrColormap, const std::string &colorBy, const std::string &colormap,                    \
        const py::object &colorRange, const std::string &show, const py::object &camera
#define PV_FRAME_VALUES                                                                                              \
    FrameArgs {                                                                                                      \
        width, height, position, target, up, fov, radius, background, minSwirl, iterations, step, skip, tubes, dvr, \
            dvrOpacity, dvrColormap, colorBy, colormap, colorRange, show, camera                                     \
    }
#define PV_RENDERER_ARGS                                                                                              \
    py::arg("spacing") = py::none(), py::arg("origin") = py::none(), py::arg("w") = py::none(),                      \
        py::arg("dims") = py::none(), py::arg("time") = py::none(), py::arg("array") = "",                           \
        py::arg("backend") = kRenderer.backend, py::arg("device") = kRenderer.device,                                \
        py::arg("vram_budget") = kRenderer.vramBudgetMiB, py::arg("host_cache") = kRenderer.hostCacheMiB,            \
        py::arg("progress") = false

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
            py::gil_scoped_release release;
            if (pv::isPvbSeries(path)) {
                auto series = std::make_shared<const pv::PvbSeries>(path);
                return Container{series->openStep(0), series, path};
            }
            return Container{std::make_shared<const pv::PvbFile>(path), nullptr, path};
        },
        py::arg("path"), "Opens a .pvb container, or a series index (then .times lists its steps, and time= picks one): "
                         "its mask is read now, its bricks when a frame or extract needs them.");

    py::class_<Renderer>(m, "Renderer", R"(A rendering session over one field (as pvcast.render takes it): frames
after the first reuse what is resident (fields, mask, decoded bricks, the pager's pool).)")
        .def(py::init([](const py::object& v, const py::object& spacing, const py::object& origin, const py::object& w,
                         const py::object& dims, const py::object& time, const std::string& array, const std::string& backend,
                         const std::string& device, double vram, double cache, bool progress) {
                 return std::make_unique<Renderer>(v, FieldArgs{spacing, origin, w, dims, time, array},
                                                   rendererOptions(backend, device, vram, cache, progress));
             }),
             py::arg("v"), py::kw_only(), PV_RENDERER_ARGS)
        .def(
            "render",
            [](Renderer& r, PV_FRAME_PARAMS, const py::object& time) { return r.render(renderOptions(PV_FRAME_VALUES), time); },
            py::kw_only(), PV_FRAME_ARGS, py::arg("time") = py::none(),
            "One frame as an (H, W, 4) uint8 array, the pixels `pvcast render` writes; time: a series' step (the one "
            "stored nearest to it; default: the session's time, else the first).")
        .def_property_readonly("times", [](const Renderer& r) {
            return r.frames().times() ? py::tuple(py::cast(r.frames().times()->times())) : py::tuple();
        })
        .def_property_readonly("stats", &Renderer::stats, "What the last frame did (backend, device, seconds, ...).")
        .def_property_readonly("backend", [](const Renderer& r) { return r.frames().backend(); })
        .def_property_readonly("device", [](const Renderer& r) { return r.frames().deviceName(); });

    m.def(
        "render",
        [](const py::object& v, const py::object& spacing, const py::object& origin, const py::object& w,
           const py::object& dims, const py::object& time, const std::string& array, const std::string& backend,
           const std::string& device, double vram, double cache, bool progress, PV_FRAME_PARAMS) {
            pv::RenderOptions ro = renderOptions(PV_FRAME_VALUES);
            Renderer r(v, FieldArgs{spacing, origin, w, dims, time, array},
                       rendererOptions(backend, device, vram, cache, progress));
            return r.render(ro);
        },
        py::arg("v"), py::kw_only(), PV_RENDERER_ARGS, PV_FRAME_ARGS,
        R"(One frame of v (an array, a name or a Container, as pvcast.extract takes it) as an (H, W, 4) uint8 array,
equal to the PNG `pvcast render` writes with the same options. A Container is paged out of core within
vram_budget MiB (0: the backend's default), as the CLI's --vram-budget. time: a series' step (the one stored nearest
to it), or the tornado's parameter, as --time. The frame keywords are render's flags
with underscores (camera_position, dvr_opacity, color_by, color_range, ...; camera: a .pvcc file, as --camera;
show: "cores", "bifurcations", "cores,bifurcations" or "none", as --show).)");

    m.def(
        "read_png",
        [](const std::string& path) {
            int w = 0, h = 0;
            std::vector<std::uint8_t> rgba;
            {
                py::gil_scoped_release release;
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
        [](const std::string& path, const py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>& img) {
            if (img.ndim() != 3 || img.shape(2) != 4) throw pv::Error("write_png needs an (H, W, 4) uint8 image");
            std::vector<std::uint8_t> rgba(img.data(), img.data() + img.size());
            py::gil_scoped_release release;
            pv::writePng(path, int(img.shape(1)), int(img.shape(0)), rgba);
        },
        py::arg("path"), py::arg("image"), "Writes an (H, W, 4) uint8 image as the CLI writes its PNG (atomically).");
}

}  // namespace pvpy
