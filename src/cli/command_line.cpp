// The CLI11 definitions of generate, extract and render, and their conversion into a Command.
#include "cli/command_line.h"

#include <cmath>
#include <cstdio>
#include <utility>

#include "core/error.h"
#include "core/fields.h"
#include "core/generators.h"

namespace pv {

namespace {

void addInputOptions(CLI::App* sub, Command& c, std::vector<double>& dims, std::vector<double>& spacing,
                     std::vector<double>& origin, bool containers = true) {
    std::string names;
    for (const auto& g : generators()) names += (names.empty() ? "" : ", ") + g.name;
    sub->add_option("input", c.in.input, "a data set (" + names + ") or a file: " + (containers ? ".pvb, " : "") +
                                              ".nhdr/.nrrd, .vtk, .vti, .vdb, Gerris OutputLocation text, or raw (with --dims)");
    sub->add_option("--dims", dims, "NX NY NZ: resolution of a data set, or of a raw file")->expected(3);
    sub->add_option("--spacing", spacing, "SX SY SZ of a raw file (world units)")->expected(3);
    sub->add_option("--origin", origin, "OX OY OZ of a raw file (world units)")->expected(3);
    sub->add_option("--time", c.in.time, "a time series' step: the one stored nearest to this time (an error outside its "
                                         "range; default: the first); the tornado data set's time parameter");
    sub->add_option("--type", c.in.type, "sample type of a raw file: f32 or f64")->capture_default_str();
    sub->add_option("--endian", c.in.endian, "byte order of a raw file: little or big")->capture_default_str();
    sub->add_option("--components", c.in.components, "values per node of a raw file (2D frames: 2 or 3)")
        ->capture_default_str();
    sub->add_option("--array", c.in.array, ".vti/.vtk input: the point array to read");
    sub->add_option("--grid", c.in.grid, ".vdb input: the Vec3 grid to read");
    sub->add_option("--dt", c.in.dt, "time between frames: of a 2D --time-series (the stacked axis' spacing), or of "
                                     "--series snapshots that record no time of their own")->capture_default_str();
    sub->add_flag("--time-series", c.timeSeries, "input is a list of 2D frames: a glob, a comma list or @listfile");
    sub->add_flag("--series", c.in.series, "input is a 3D time series: one snapshot per file (any reader), a glob, a "
                                           "comma list or @listfile")
        ->excludes("--time-series");
}

void addWOption(CLI::App* sub, Command& c) {
    sub->add_option("--w", c.in.w, "second field: a (acceleration Jv), b (jerk (grad a) v), Da (a time series' material "
                                   "acceleration dv/dt + Jv) or a file on the same grid")
        ->capture_default_str();
}

// The strength criterion, shared by extract, convert and render (README, "Strength").
void addStrengthOption(CLI::App* sub, Command& c, const char* defaultText) {
    sub->add_option("--min-strength", c.render.minStrength,
                    std::string("keep lines only where |J| >= S rms|v| / L (L: the domain's largest extent), which removes "
                                "those of nearly uniform flow; no units, so v and c v keep the same lines; 0 keeps "
                                "every line (default: ") + defaultText + ")")
        ->check(CLI::NonNegativeNumber);
}

void addVerbosity(CLI::App* sub, Command& c) {
    sub->add_flag("-q,--quiet", c.quiet, "no progress and no summary");
    sub->add_flag("-v,--verbose", c.verbose, "print mask statistics and timings");
}

Vec3d vec3Of(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

std::string numberText(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    return buf;
}

// CLI11 reads "nan", "inf" and 1e30 as doubles, and its PositiveNumber lets NaN through (NaN <= 0 is false).
void requireFinite(const char* option, const std::vector<double>& values) {
    for (double x : values)
        if (!std::isfinite(x)) throw CLI::ValidationError(option, "must be finite, got " + numberText(x));
}

// A size in MiB: finite, within [least, 1 PiB] (beyond that the byte count overflows), and above 0 when least is 0
// but zero is not allowed.
void requireMiB(const char* option, double mib, bool zeroAllowed) {
    constexpr double kMaxMiB = double(std::uint64_t(1) << 30);  // 1 PiB
    if (!std::isfinite(mib) || mib < 0 || (!zeroAllowed && mib == 0) || mib > kMaxMiB)
        throw CLI::ValidationError(option, "must be " + std::string(zeroAllowed ? "a non-negative" : "a positive") +
                                               " number of MiB up to 1073741824 (1 PiB), got " + numberText(mib));
}

// The subcommand argv names, if it names an unknown one: CLI11 would only say "A subcommand is required".
void checkSubcommand(CLI::App& app, int argc, const char* const* argv) {
    if (argc < 2 || argv[1][0] == '-') return;
    for (const CLI::App* sub : app.get_subcommands({}))
        if (sub->get_name() == argv[1]) return;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + sub->get_name();
    throw CLI::ParseError("unknown subcommand '" + std::string(argv[1]) + "' (pvcast knows " + names + ")",
                          CLI::ExitCodes::ExtrasError);
}

bool onOff(const std::string& s, const char* what) {
    if (s == "on") return true;
    if (s == "off") return false;
    throw CLI::ValidationError(what, "must be on or off, got '" + s + "'");
}

}  // namespace

CommandLine::CommandLine() : app_("pvcast: parallel-vectors lines (vortex corelines, bifurcation lines) of flow fields") {
    app_.require_subcommand(1);
    app_.set_version_flag("--version", PV_VERSION);

    generate_ = app_.add_subcommand("generate", "write an analytic data set to a file (.nhdr, .nrrd or raw)");
    generate_->add_option("name", cmd_.in.input, "data set name")->required();
    generate_->add_option("-o,--output", cmd_.output, "output file")->required();
    generate_->add_option("--dims", dims_, "NX NY NZ")->expected(3);
    generate_->add_option("--time", cmd_.in.time, "time parameter of the tornado data set");
    addVerbosity(generate_, cmd_);

    extract_ = app_.add_subcommand("extract", "extract PV lines by subdivision into legacy VTK polydata");
    addInputOptions(extract_, cmd_, dims_, spacing_, origin_);
    addWOption(extract_, cmd_);
    extract_->add_option("-o,--output", cmd_.output, "output .vtk file")->required();
    extract_->add_flag("--all-times", cmd_.allTimes, "a time series: one .vtk per step (NAME-NNNNN.vtk) and NAME.vtk.series, "
                                                     "which ParaView opens as one time-varying data set; lines carry a "
                                                     "track_id that follows each line from step to step");
    extract_->add_option("--tolerance", cmd_.tolerance, "relative residual at which subdivision stops")
        ->capture_default_str();
    const std::string strengthDefault = std::to_string(kDefaultMinStrength).substr(0, 3);
    addStrengthOption(extract_, cmd_, (strengthDefault + "; a container's own").c_str());
    addVerbosity(extract_, cmd_);

    convert_ = app_.add_subcommand("convert", "convert a field into a sparse .pvb brick container");
    addInputOptions(convert_, cmd_, dims_, spacing_, origin_, false);  // a container is output, not input
    addWOption(convert_, cmd_);
    convert_->add_option("-o,--output", cmd_.output, "output .pvb container (with --series: the series' index, its "
                                                     "steps in NAME.steps/), or .nrrd/.nhdr for the dense velocity")
        ->required();
    convert_->add_option("--radius", cmd_.render.radius, "tube radius the mask is dilated by, world units (default: one voxel)");
    convert_->add_option("--nan", cmd_.nan, "refuse: NaN/Inf stop the conversion; zero: replace them by 0")
        ->capture_default_str();
    convert_->add_option("--export-nanovdb", cmd_.exportNanoVdb, "also write v, w, mask and scalars as standard NanoVDB grids");
    convert_->add_option("--level", cmd_.zstdLevel, "zstd compression level")->capture_default_str();
    addStrengthOption(convert_, cmd_, (strengthDefault + "; recorded in the container, whose mask holds only the lines it keeps").c_str());
    addVerbosity(convert_, cmd_);

    info_ = app_.add_subcommand("info", "describe an input field or a .pvb container");
    addInputOptions(info_, cmd_, dims_, spacing_, origin_);
    info_->add_flag("--json", cmd_.json, "print JSON for scripts");

    render_ = app_.add_subcommand("render", "ray cast the PV lines as tubes into a PNG");
    addRenderOptions(render_);
    render_->add_option("-o,--output", cmd_.output, "output .png file");
    render_->add_option("--stats-json", cmd_.statsJson, "write work and paging counters of the frame to this JSON file");

    view_ = app_.add_subcommand("view", "explore the PV lines in a window: orbit, zoom and change parameters live "
                                        "(takes every render option but -o)");
    addRenderOptions(view_);
    view_->add_option("--script", cmd_.script, "a file of events to run (orbit, set, wait, screenshot, ...; see README)");
    view_->add_option("--screenshot", cmd_.screenshot, "render until the frame converges, write it to this .png and exit");
    view_->add_option("--frame-log", cmd_.frameLog, "write one JSON line per presented frame to this file");
    view_->add_flag("--validation", cmd_.validation, "Vulkan validation layers on; any message they report fails the run");
    view_->add_option("--coarse-stride", cmd_.coarseStride, "progressive refinement: the first pass after a change "
                                                            "renders every Nth pixel (1, 2, 4, 8 or 16)")
        ->capture_default_str();
}

void CommandLine::addRenderOptions(CLI::App* sub) {
    RenderOptions& r = cmd_.render;
    addInputOptions(sub, cmd_, dims_, spacing_, origin_);
    addWOption(sub, cmd_);
    sub->add_option("--width", r.width, "image width in pixels")->capture_default_str();
    sub->add_option("--height", r.height, "image height in pixels")->capture_default_str();
    sub->add_option("--camera-position", camPos_, "X Y Z (default: a far view framing the domain)")->expected(3);
    sub->add_option("--camera-target", camTarget_, "X Y Z (default: the domain centre)")->expected(3);
    sub->add_option("--camera-up", camUp_, "X Y Z (default: 0 0 1)")->expected(3);
    sub->add_option("--fov", r.camera.fovDeg, "vertical field of view, degrees")->capture_default_str();
    sub->add_option("--radius", r.radius, "tube radius, world units (default: one voxel)");
    sub->add_option("--background", background_, "R G B in [0, 1]")->expected(3);
    sub->add_option("--min-swirl", r.minSwirl, "hide tubes with smaller swirling strength")->capture_default_str();
    addStrengthOption(sub, cmd_, (std::to_string(kDefaultMinStrength).substr(0, 3) + "; a container's own").c_str());
    sub->add_option("--iterations", r.iterations, "Newton iterations per seed")->capture_default_str();
    sub->add_option("--step", r.stepVoxels, "ray step in voxels (of the smallest spacing)")->capture_default_str();
    sub->add_option("--filter", filter_, "on: seed Newton only in PV-mask cells; off: everywhere (= --skip none)")
        ->capture_default_str();
    sub->add_option("--skip", skip_, "empty-space skipping: none, mask (per-cell filter) or hdda (default: also "
                                      "jump over empty leaves and nodes)");
    sub->add_option("--tubes", tubes_, "cylinder or sphere")->capture_default_str();
    sub->add_option("--dvr", dvr_, "on: context volume rendering of vorticity magnitude")->capture_default_str();
    sub->add_option("--context-max", r.contextMax, "the vorticity magnitude at the top of the context's transfer "
                                                   "function (default: the data's largest)")
        ->check(CLI::NonNegativeNumber);
    sub->add_option("--camera", cmd_.cameraFile, "a ParaView camera file (.pvcc): position, focal point, view up, view angle")
        ->excludes(sub->get_option("--camera-position"))
        ->excludes(sub->get_option("--camera-target"))
        ->excludes(sub->get_option("--camera-up"))
        ->excludes(sub->get_option("--fov"));
    sub->add_option("--color-by", colorBy_, "class: green corelines, yellow bifurcation lines; swirl: swirling strength "
                                            "through --colormap")
        ->capture_default_str();
    sub->add_option("--colormap", colormap_, "viridis, magma, inferno, plasma, cividis or ramp")->capture_default_str();
    sub->add_option("--color-range", colorRange_, "LO HI: swirling strengths at the colormap's ends (default: 0 to half "
                                                  "the peak vorticity magnitude)")
        ->expected(2);
    sub->add_option("--show", show_, "line classes drawn: cores, bifurcations, cores,bifurcations or none")
        ->capture_default_str();
    sub->add_option("--dvr-opacity", r.dvrOpacity, "context volume: extinction per voxel at the peak vorticity")
        ->capture_default_str();
    sub->add_option("--dvr-colormap", dvrColormap_, "context volume colours: ramp (blue to red) or a --colormap name")
        ->capture_default_str();
    sub->add_option("--backend", cmd_.backend, "vulkan, cpu or auto (Vulkan when a device exists, else the CPU)")
        ->capture_default_str();
    sub->add_option("--device", cmd_.device, "Vulkan device: index or name substring (see --list-devices)");
    sub->add_flag("--list-devices", cmd_.listDevices, "print the Vulkan devices and exit");
    sub->add_option("--vram-budget", cmd_.vramBudgetMiB,
                    "MiB of device memory for bricks, topology and buffers; beyond it bricks are paged in on "
                    "demand (default: the device heap less a margin; CPU: half the RAM)");
    sub->add_option("--host-cache", cmd_.hostCacheMiB, "MiB of decoded bricks kept on the host when paging")
        ->capture_default_str();  // both checked in parse(): CLI11's checks let NaN and 1e30 through
    addVerbosity(sub, cmd_);
}

// --color-by, --colormap, --color-range, --show and --dvr-colormap into the render options.
void CommandLine::parseColouring(RenderOptions& r) const {
    if (colorBy_ == "class") r.colorBy = pvk::PV_COLOR_CLASS;
    else if (colorBy_ == "swirl") r.colorBy = pvk::PV_COLOR_SWIRL;
    else throw CLI::ValidationError("--color-by", "must be class or swirl, got '" + colorBy_ + "'");
    try {
        r.colormap = colormapId(colormap_);
    } catch (const Error& e) {
        throw CLI::ValidationError("--colormap", e.what());
    }
    try {
        r.dvrColormap = colormapId(dvrColormap_);
    } catch (const Error& e) {
        throw CLI::ValidationError("--dvr-colormap", e.what());
    }
    if (!colorRange_.empty()) {
        if (!(std::isfinite(colorRange_[0]) && std::isfinite(colorRange_[1]) && colorRange_[1] > colorRange_[0]))
            throw CLI::ValidationError("--color-range", "needs two finite numbers LO < HI");
        r.colorRange = std::array<double, 2>{colorRange_[0], colorRange_[1]};
    }
    try {
        applyShowList(r, show_);
    } catch (const Error& e) {
        throw CLI::ValidationError("--show", e.what());
    }
}

Command CommandLine::parseOnto(const Command& base, const std::vector<std::string>& renderFlags) {
    // The bound variables start from base, so a flag not given keeps base's value.
    cmd_ = base;
    cmd_.cameraFile.clear();
    const RenderOptions& r = base.render;
    filter_ = "on";
    skip_ = skipName(r.skip);
    tubes_ = r.spheres ? "sphere" : "cylinder";
    dvr_ = r.dvr ? "on" : "off";
    colorBy_ = r.colorBy == pvk::PV_COLOR_SWIRL ? "swirl" : "class";
    colormap_ = colormapName(r.colormap);
    dvrColormap_ = colormapName(r.dvrColormap);
    show_ = r.showCores && r.showBifurcations ? "cores,bifurcations" : r.showCores ? "cores" : r.showBifurcations ? "bifurcations" : "none";
    colorRange_ = r.colorRange ? std::vector<double>{(*r.colorRange)[0], (*r.colorRange)[1]} : std::vector<double>{};
    auto vec = [](const Vec3d& v) { return std::vector<double>{v[0], v[1], v[2]}; };
    camPos_ = r.camera.position ? vec(*r.camera.position) : std::vector<double>{};
    camTarget_ = r.camera.target ? vec(*r.camera.target) : std::vector<double>{};
    camUp_ = vec(r.camera.up);
    background_ = vec(r.background);
    std::vector<const char*> argv{"pvcast", "render", base.in.input.c_str()};
    for (const std::string& f : renderFlags) argv.push_back(f.c_str());
    argv.push_back("-o");
    argv.push_back("unused.png");
    return parse(int(argv.size()), argv.data());
}

Command CommandLine::parse(int argc, const char* const* argv) {
    checkSubcommand(app_, argc, argv);
    app_.parse(argc, argv);
    Command c = cmd_;
    // input and -o are required everywhere except for `render --list-devices` (and view needs no -o).
    bool listing = (render_->parsed() || view_->parsed()) && c.listDevices;
    if (!generate_->parsed() && c.in.input.empty() && !listing) throw CLI::RequiredError("input");
    if (render_->parsed() && c.output.empty() && !listing) throw CLI::RequiredError("--output");
    for (CLI::App* sub : {extract_, render_, convert_, info_, view_})
        if (sub->parsed()) {
            // A time given picks a series' step for every command, and is a frame's parameter for render and view;
            // parseOnto's flags without one keep base's.
            if (sub->count("--time")) {
                c.in.timeGiven = true;
                if (sub == render_ || sub == view_) c.render.time = c.in.time;
            }
            if (sub->count("--dt")) c.in.dtGiven = true;
        }
    if (generate_->parsed()) c.kind = Command::Generate;
    else if (extract_->parsed()) c.kind = Command::Extract;
    else if (convert_->parsed()) c.kind = Command::Convert;
    else if (info_->parsed()) c.kind = Command::Info;
    else if (view_->parsed()) c.kind = Command::View;
    else c.kind = Command::Render;
    if (!dims_.empty()) {
        for (double d : dims_)
            if (!(d >= 1 && d <= 2147483647.0) || d != std::floor(d))
                throw CLI::ValidationError("--dims", "must be three positive integers");
        c.in.dims = {int(dims_[0]), int(dims_[1]), int(dims_[2])};
    }
    if (!spacing_.empty()) {
        c.in.spacing = vec3Of(spacing_);
        for (double s : spacing_)
            if (!(s > 0)) throw CLI::ValidationError("--spacing", "must be positive, got " + numberText(s));
    }
    for (auto [name, values] : {std::pair{"--spacing", &spacing_}, {"--origin", &origin_}, {"--camera-position", &camPos_},
                                {"--camera-target", &camTarget_}, {"--camera-up", &camUp_}, {"--background", &background_}})
        requireFinite(name, *values);
    if (!origin_.empty()) c.in.origin = vec3Of(origin_);
    if (!camPos_.empty()) c.render.camera.position = vec3Of(camPos_);
    if (!camTarget_.empty()) c.render.camera.target = vec3Of(camTarget_);
    if (!camUp_.empty()) c.render.camera.up = vec3Of(camUp_);
    if (!background_.empty()) c.render.background = vec3Of(background_);
    bool filter = onOff(filter_, "--filter");
    if (skip_.empty()) c.render.skip = filter ? pvk::PV_SKIP_HDDA : pvk::PV_SKIP_NONE;
    else if (skip_ == "none") c.render.skip = pvk::PV_SKIP_NONE;
    else if (skip_ == "mask") c.render.skip = pvk::PV_SKIP_MASK;
    else if (skip_ == "hdda") c.render.skip = pvk::PV_SKIP_HDDA;
    else throw CLI::ValidationError("--skip", "must be none, mask or hdda, got '" + skip_ + "'");
    if (!filter && c.render.skip != pvk::PV_SKIP_NONE)
        throw CLI::ValidationError("--filter", "off contradicts --skip " + skip_);
    c.render.dvr = onOff(dvr_, "--dvr");
    if (tubes_ != "cylinder" && tubes_ != "sphere")
        throw CLI::ValidationError("--tubes", "must be cylinder or sphere, got '" + tubes_ + "'");
    c.render.spheres = tubes_ == "sphere";
    parseColouring(c.render);
    if (c.coarseStride < 1 || c.coarseStride > 16 || (c.coarseStride & (c.coarseStride - 1)) != 0)
        throw CLI::ValidationError("--coarse-stride", "must be 1, 2, 4, 8 or 16");
    c.render.quiet = c.quiet;
    if (c.backend != "auto" && c.backend != "cpu" && c.backend != "vulkan")
        throw CLI::ValidationError("--backend", "must be vulkan, cpu or auto, got '" + c.backend + "'");
    if (c.nan != "refuse" && c.nan != "zero") throw CLI::ValidationError("--nan", "must be refuse or zero, got '" + c.nan + "'");
    if (c.in.type != "f32" && c.in.type != "f64") throw CLI::ValidationError("--type", "must be f32 or f64");
    if (c.in.endian != "little" && c.in.endian != "big") throw CLI::ValidationError("--endian", "must be little or big");
    if (!(c.in.dt > 0 && std::isfinite(c.in.dt))) throw CLI::ValidationError("--dt", "must be positive and finite");
    requireFinite("--time", {c.in.time});
    // --radius is optional (0 picks one voxel), but when given it must be a radius: never a silent fallback for NaN.
    CLI::App* sub = render_->parsed() ? render_ : view_->parsed() ? view_ : convert_->parsed() ? convert_ : nullptr;
    if (sub && sub->count("--radius") && !(c.render.radius > 0 && std::isfinite(c.render.radius)))
        throw CLI::ValidationError("--radius", "must be a positive number of world units, got " + numberText(c.render.radius));
    if (render_->parsed() || view_->parsed()) {
        if (sub->count("--vram-budget")) requireMiB("--vram-budget", c.vramBudgetMiB, false);
        requireMiB("--host-cache", c.hostCacheMiB, true);
        requireFinite("--fov", {c.render.camera.fovDeg});
        requireFinite("--min-swirl", {c.render.minSwirl});
        requireFinite("--dvr-opacity", {c.render.dvrOpacity});
    }
    if (!(c.tolerance > 0 && std::isfinite(c.tolerance))) throw CLI::ValidationError("--tolerance", "must be positive and finite");
    if (c.zstdLevel < 1 || c.zstdLevel > 22) throw CLI::ValidationError("--level", "must be a zstd level from 1 to 22");
    return c;
}

}  // namespace pv
