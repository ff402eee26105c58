// The entries of the parameter table (input/params.h): one per option, in the order help texts list them.
#include <string>

#include "core/extract.h"
#include "core/fields.h"
#include "core/generators.h"
#include "input/param_builder.h"

namespace pv {

namespace {

constexpr unsigned kData = kCmdExtract | kCmdRender | kCmdView | kCmdConvert | kCmdInfo;  // commands that read data
constexpr unsigned kFrames = kCmdRender | kCmdView;
constexpr unsigned kLines = kCmdExtract | kCmdRender | kCmdView | kCmdConvert;  // commands that find lines
constexpr double kMaxMiB = double(1ull << 30);                                   // 1 PiB: beyond it bytes overflow

using G = ParamGroup;
using B = ParamBuilder;

std::vector<std::string> colormapNames() {
    std::vector<std::string> names;
    for (int i = 0; i < pvk::PV_CMAP_COUNT; ++i) names.push_back(colormapName(i));
    return names;
}

std::string dataSetNames() {
    std::string names;
    for (const auto& g : generators()) names += (names.empty() ? "" : ", ") + g.name;
    return names;
}

std::string showText(const RenderOptions& r) {
    return r.showCores && r.showBifurcations ? "cores,bifurcations"
           : r.showCores                      ? "cores"
           : r.showBifurcations               ? "bifurcations"
                                              : "none";
}

// A parameter whose value, once set, sets more (`after`), and that `get` spells back (null: the builder's).
Param then(Param p, std::function<void(Settings&)> after,
           std::function<std::optional<std::vector<std::string>>(const Settings&)> get = nullptr) {
    p.set = [set = p.set, after](Settings& s, const std::vector<std::string>& v) {
        set(s, v);
        after(s);
    };
    if (get) p.get = std::move(get);
    return p;
}

std::vector<Param> makeTable() {
    const std::string minStrengthDefault = numberText(kDefaultMinStrength);
    return {
        // ---- where the field comes from ----------------------------------------------------------------------
        B("dims", kData | kCmdGenerate, G::Input)
            .dims([](Settings& s) -> Dims& { return s.in.dims; })
            .metavar("NX NY NZ")
            .help("nodes per axis of a data set (" + dataSetNames() + "), or of a raw file")
            .defaultNote("the data set's own")
            .example({"24", "20", "16"}),
        B("spacing", kData, G::Input)
            .vec3([](Settings& s) -> Vec3d& { return s.in.spacing; })
            .above(0)
            .metavar("SX SY SZ")
            .unit("world units")
            .help("node spacing of a raw file or array")
            .example({"0.5", "0.5", "1"}),
        B("origin", kData, G::Input)
            .vec3([](Settings& s) -> Vec3d& { return s.in.origin; })
            .metavar("OX OY OZ")
            .unit("world units")
            .help("position of the first node of a raw file or array")
            .example({"-1", "0", "2.5"}),
        // A time picks the step of a series a frame shows (so it changes from frame to frame), and it is the
        // tornado's parameter when that field is made.
        then(B("time", kData | kCmdGenerate, G::Frame)
                 .number([](Settings& s) -> double& { return s.in.time; })
                 .metavar("T")
                 .help("a time series' step: the one stored nearest to T (an error outside its range); the tornado "
                       "data set's time parameter")
                 .defaultNote("a series' first step; the tornado's 0")
                 .opensWith()
                 .notInViewerSet()
                 .example({"2"}),
             [](Settings& s) {
                 s.in.timeGiven = true;
                 s.render.time = s.in.time;
             },
             [](const Settings& s) -> std::optional<std::vector<std::string>> {
                 if (s.render.time) return std::vector<std::string>{numberText(*s.render.time)};
                 if (s.in.timeGiven) return std::vector<std::string>{numberText(s.in.time)};
                 return std::nullopt;
             }),
        B("type", kData, G::Input)
            .choiceText([](Settings& s) -> std::string& { return s.in.type; }, {"f32", "f64"})
            .help("sample type of a raw file")
            .example({"f64"}),
        B("endian", kData, G::Input)
            .choiceText([](Settings& s) -> std::string& { return s.in.endian; }, {"little", "big"})
            .help("byte order of a raw file")
            .example({"big"}),
        B("components", kData, G::Input)
            .integer([](Settings& s) -> int& { return s.in.components; })
            .range(1, 16)
            .metavar("N")
            .help("values per node of a raw file (2D frames: 2 or 3)")
            .example({"2"}),
        B("array", kData, G::Input)
            .text([](Settings& s) -> std::string& { return s.in.array; })
            .metavar("NAME")
            .help(".vti/.vtk input: the point array to read")
            .defaultNote("the file's vectors")
            .example({"velocity"}),
        B("grid", kData, G::Input)
            .text([](Settings& s) -> std::string& { return s.in.grid; })
            .metavar("NAME")
            .help(".vdb input: the Vec3 grid to read")
            .defaultNote("the file's only Vec3 grid")
            .example({"v"}),
        then(B("dt", kData, G::Input)
                 .number([](Settings& s) -> double& { return s.in.dt; })
                 .above(0)
                 .metavar("DT")
                 .help("time between frames: of a 2D --time-series (the stacked axis' spacing), or of --series "
                       "snapshots that record no time of their own (those that do are checked against it)")
                 .example({"0.25"}),
             [](Settings& s) { s.in.dtGiven = true; }),
        B("mask-array", kData, G::Input)
            .text([](Settings& s) -> std::string& { return s.in.maskArray; })
            .metavar("NAME")
            .help("which nodes hold flow, nonzero = fluid: a point or cell array of a .vti, a float, int32, bool or mask "
                  "grid of a .vdb, else a scalar file on the lattice (NRRD, raw); the others are left out of the mask, "
                  "the lines and the image")
            .defaultNote("a .vti's vtkGhostType or vtkValidPointMask where it has one, else every node")
            .example({"fluid"}),
        B("nan-as-solid", kData, G::Input)
            .flag([](Settings& s) -> bool& { return s.in.nanAsSolid; })
            .help("take nodes holding NaN or Inf as no fluid and leave them out (without it NaN and Inf refuse the "
                  "input)"),
        B("time-series", kData, G::Input)
            .flag([](Settings& s) -> bool& { return s.timeSeries; })
            .excludes({"series"})
            .help("the input is a list of 2D frames: a glob, a comma list or @listfile"),
        B("series", kData, G::Input)
            .flag([](Settings& s) -> bool& { return s.in.series; })
            .help("the input is a 3D time series: one snapshot per file (any format), a glob, a comma list or "
                  "@listfile"),
        B("w", kLines, G::Input)
            .text([](Settings& s) -> std::string& { return s.in.w; })
            .metavar("a|b|Da|PATH")
            .help("second field: a (acceleration Jv), b (jerk (grad a) v), Da (a time series' material acceleration "
                  "dv/dt + Jv), liutex (the Liutex core lines: the Liutex vector R takes v's place, R || grad |R|; with "
                  "--min-strength 0, as |grad R| vanishes on its cores) or a file on the same grid")
            .example({"b"}),
        B("observer", kLines, G::Input)
            .choiceText([](Settings& s) -> std::string& { return s.in.observer; }, {"none", "optimal"})
            .liveInViewer()
            .help("whose vortex cores: none (the frame the data is given in) or optimal (objective cores: per node the "
                  "rigid observer that makes the flow most steady over --observer-radius, whose v and material "
                  "acceleration take v's and w's place; needs a time series of snapshots, w = a or Da)")
            .example({"optimal"}),
        B("observer-radius", kLines, G::Input)
            .integer([](Settings& s) -> int& { return s.in.observerRadius; })
            .liveInViewer()
            .range(1, 64)
            .metavar("R")
            .unit("voxels")
            .help("--observer optimal: the neighbourhood the observer makes steady, a cube of 2R + 1 nodes a side")
            .example({"4"}),

        // ---- which lines -------------------------------------------------------------------------------------
        B("all-times", kCmdExtract, G::Run)
            .flag([](Settings& s) -> bool& { return s.allTimes; })
            .fronts(kFrontCli)
            .help("a time series: one line file per step (NAME-NNNNN.vtk, or .vtp for -o NAME.vtp) and NAME.vtk.series "
                  "(-o's name and .series), which ParaView opens as one time-varying data set; each line carries a "
                  "track_id that follows it from step to step (Python: extract_all_times)"),
        B("tolerance", kCmdExtract, G::Lines)
            .number([](Settings& s) -> double& { return s.tolerance; })
            .range(0, 1, true, true)
            .metavar("TOL")
            .help("relative residual |v x w| / (rms|v| rms|w|) at which subdivision stops")
            .example({"1e-06"}),
        B("min-strength", kLines, G::Frame)
            .number([](Settings& s) -> double& { return s.render.minStrength; })
            .atLeast(0)
            .metavar("S")
            .help("keep lines only where |J| >= S rms|v| / L (L: the domain's largest extent), which removes those "
                  "of nearly uniform flow; no units, so v and c v keep the same lines; 0 keeps every line")
            .defaultNote(minStrengthDefault + "; a container's own")
            .example({"0.3"}),
        B("min-swirl", kCmdExtract | kFrames, G::Frame)
            .number([](Settings& s) -> double& { return s.render.minSwirl; })
            .atLeast(0)
            .metavar("S")
            .help("hide lines (tubes, or extracted points) whose swirling strength, in 1 / time units, is smaller")
            .example({"0.5"}),
        B("reconstruction", kCmdExtract | kFrames, G::Frame)
            .choiceBool([](Settings& s) -> bool& { return s.render.cubic; },
                        {std::begin(kReconstructions), std::end(kReconstructions)})
            .help("what roots, tubes and extracted points are placed and classified on: cubic (tricubic Catmull-Rom, "
                  "C1 across cell faces) or linear (trilinear, the face filter's own interpolant)")
            .example({"linear"}),
        B("radius", kFrames | kCmdConvert, G::Frame)
            .number([](Settings& s) -> double& { return s.render.radius; })
            .above(0)
            .metavar("R")
            .unit("world units")
            .help("tube radius; convert: the radius the mask is dilated by")
            .defaultNote("one voxel, the largest spacing")
            .example({"0.05"}),

        // ---- the frame ---------------------------------------------------------------------------------------
        B("width", kFrames, G::Frame)
            .integer([](Settings& s) -> int& { return s.render.width; })
            .range(1, 16384)
            .metavar("PX")
            .unit("pixels")
            .help("image width")
            .notInViewerSet()
            .example({"320"}),
        B("height", kFrames, G::Frame)
            .integer([](Settings& s) -> int& { return s.render.height; })
            .range(1, 16384)
            .metavar("PX")
            .unit("pixels")
            .help("image height")
            .notInViewerSet()
            .example({"200"}),
        B("camera-position", kFrames, G::Frame)
            .optionalVec3([](Settings& s) -> std::optional<Vec3d>& { return s.render.camera.position; })
            .metavar("X Y Z")
            .unit("world units")
            .help("where the camera is")
            .defaultNote("a far view framing the domain")
            .example({"-1.5", "-9", "4.2"}),
        B("camera-target", kFrames, G::Frame)
            .optionalVec3([](Settings& s) -> std::optional<Vec3d>& { return s.render.camera.target; })
            .metavar("X Y Z")
            .unit("world units")
            .help("the point the camera looks at")
            .defaultNote("the domain's centre")
            .example({"0.1", "0.2", "0.3"}),
        B("camera-up", kFrames, G::Frame)
            .vec3([](Settings& s) -> Vec3d& { return s.render.camera.up; })
            .metavar("X Y Z")
            .help("the camera's up direction")
            .example({"0", "1", "0"}),
        B("fov", kFrames, G::Frame)
            .number([](Settings& s) -> double& { return s.render.camera.fovDeg; })
            .range(0, 180, true, true)
            .metavar("DEG")
            .unit("degrees")
            .help("vertical field of view")
            .example({"40"}),
        B("camera", kFrames, G::Frame)
            .text([](Settings& s) -> std::string& { return s.cameraFile; })
            .metavar("FILE.pvcc")
            .help("a ParaView camera file: position, focal point, view up and view angle")
            .excludes({"camera-position", "camera-target", "camera-up", "fov"})
            .defaultNote("none"),
        B("background", kFrames, G::Frame)
            .vec3([](Settings& s) -> Vec3d& { return s.render.background; })
            .range(0, 1)
            .metavar("R G B")
            .help("background colour, components in [0, 1]")
            .example({"1", "1", "1"}),
        B("iterations", kFrames, G::Frame)
            .integer([](Settings& s) -> int& { return s.render.iterations; })
            .range(1, 100)
            .metavar("N")
            .help("Newton iterations per seed")
            .example({"6"}),
        B("step", kFrames, G::Frame)
            .number([](Settings& s) -> double& { return s.render.stepVoxels; })
            .range(0.05, 8)
            .metavar("VOXELS")
            .unit("voxels")
            .help("ray step, in units of the smallest spacing")
            .example({"0.75"}),
        B("filter", kFrames, G::Frame)
            .custom(
                ParamType::Choice,
                [](Settings& s, const std::vector<std::string>& v) {
                    if (v[0] == "off") s.filterOff = true;
                    else if (v[0] != "on") throw ParamError("must be on or off, got '" + v[0].substr(0, 40) + "'");
                },
                [](const Settings&) { return std::optional<std::vector<std::string>>(); })
            .metavar("on|off")
            .fronts(kFrontCli)
            .help("on: seed Newton only in PV-mask cells; off: everywhere (the same as --skip none)")
            .defaultNote("on"),
        B("skip", kFrames, G::Frame)
            .choiceIndex([](Settings& s) -> int& { return s.render.skip; }, {"none", "mask", "hdda"})
            .help("empty-space skipping: none, mask (the per-cell filter) or hdda (also jump over empty leaves and "
                  "nodes)")
            .example({"mask"}),
        B("tubes", kFrames, G::Frame)
            .choiceBool([](Settings& s) -> bool& { return s.render.spheres; }, {"cylinder", "sphere"})
            .help("the shape drawn about each line point")
            .example({"sphere"}),
        B("dvr", kFrames, G::Frame)
            .choiceBool([](Settings& s) -> bool& { return s.render.dvr; }, {"off", "on"})
            .help("on: context volume rendering of the vorticity magnitude")
            .example({"on"}),
        B("context-max", kFrames, G::Frame)
            .number([](Settings& s) -> double& { return s.render.contextMax; })
            .atLeast(0)
            .metavar("X")
            .help("the vorticity magnitude at the top of the context's transfer function")
            .defaultNote("the 99.5% quantile of the data's, which info and -v print")
            .example({"3"}),
        B("dvr-opacity", kFrames, G::Frame)
            .number([](Settings& s) -> double& { return s.render.dvrOpacity; })
            .range(0, 1e6)
            .metavar("X")
            .help("context volume: extinction per voxel at the top of its range")
            .defaultNote("from the data: a ray along the domain's longest axis keeps about a third of the light behind "
                         "it, and a vortex core 8 voxels across at the top at least as much")
            .example({"0.08"}),
        B("dvr-colormap", kFrames, G::Frame)
            .choiceIndex([](Settings& s) -> int& { return s.render.dvrColormap; }, colormapNames())
            .help("context volume colours: ramp (blue to red) or a colormap")
            .example({"viridis"}),
        B("color-by", kFrames, G::Frame)
            .choiceIndex([](Settings& s) -> int& { return s.render.colorBy; }, {"class", "swirl"})
            .help("class: green corelines, yellow bifurcation lines; swirl: swirling strength through --colormap")
            .example({"swirl"}),
        B("colormap", kFrames, G::Frame)
            .choiceIndex([](Settings& s) -> int& { return s.render.colormap; }, colormapNames())
            .help("the tubes' colormap for --color-by swirl")
            .example({"magma"}),
        B("color-range", kFrames, G::Frame)
            .optionalPair([](Settings& s) -> std::optional<std::array<double, 2>>& { return s.render.colorRange; })
            .metavar("LO HI")
            .help("swirling strengths at the colormap's ends")
            .defaultNote("0 to half the peak vorticity magnitude")
            .example({"0.1", "2"}),
        B("show", kFrames, G::Frame)
            .custom(
                ParamType::Text,
                [](Settings& s, const std::vector<std::string>& v) {
                    try {
                        applyShowList(s.render, v[0]);
                    } catch (const Error& e) {
                        throw ParamError(e.what());
                    }
                },
                [](const Settings& s) { return std::optional<std::vector<std::string>>({showText(s.render)}); })
            .metavar("LIST")
            .help("line classes drawn: cores, bifurcations, cores,bifurcations or none")
            .example({"cores"}),

        B("outline", kFrames, G::Frame)
            .flag([](Settings& s) -> bool& { return s.render.outline; })
            .help("draw the domain's bounding box"),
        B("legend", kFrames, G::Frame)
            .flag([](Settings& s) -> bool& { return s.render.legend; })
            .help("draw a legend: the line classes' colours, or the colormap's bar with its range and units, and the "
                  "context volume's bar with --dvr on"),
        B("axes", kFrames, G::Frame)
            .flag([](Settings& s) -> bool& { return s.render.axes; })
            .help("draw an axes triad (x red, y green, z blue)"),

        // ---- the renderer ------------------------------------------------------------------------------------
        B("backend", kFrames, G::Renderer)
            .choiceText([](Settings& s) -> std::string& { return s.backend; }, {"auto", "cpu", "vulkan"})
            .help("auto: a Vulkan GPU when one opens, else the CPU backend (lavapipe only when asked for)")
            .example({"cpu"}),
        B("device", kFrames, G::Renderer)
            .text([](Settings& s) -> std::string& { return s.device; })
            .metavar("N|NAME")
            .help("Vulkan device: index or name substring (see --list-devices)")
            .defaultNote("the first GPU")
            .example({"llvmpipe"}),
        B("vram-budget", kFrames, G::Renderer)
            .number([](Settings& s) -> double& { return s.vramBudgetMiB; })
            .range(0, kMaxMiB, true)
            .metavar("MiB")
            .unit("MiB")
            .help("device memory for bricks, topology and frame buffers; beyond it bricks are paged in on demand")
            .defaultNote("the device heap less a quarter; CPU backend: half the RAM")
            .example({"64"}),
        B("host-cache", kFrames, G::Renderer)
            .number([](Settings& s) -> double& { return s.hostCacheMiB; })
            .range(0, kMaxMiB)
            .metavar("MiB")
            .unit("MiB")
            .help("decoded bricks kept on the host while paging")
            .example({"128"}),

        // ---- convert -----------------------------------------------------------------------------------------
        B("nan", kCmdConvert, G::Convert)
            .choiceText([](Settings& s) -> std::string& { return s.nan; }, {"refuse", "zero"})
            .help("refuse: NaN/Inf stop the conversion; zero: replace them by 0")
            .example({"zero"}),
        B("level", kCmdConvert, G::Convert)
            .integer([](Settings& s) -> int& { return s.zstdLevel; })
            .range(1, 22)
            .metavar("N")
            .help("zstd compression level")
            .example({"5"}),
        B("export-nanovdb", kCmdConvert, G::Convert)
            .text([](Settings& s) -> std::string& { return s.exportNanoVdb; })
            .metavar("FILE.nvdb")
            .fronts(kFrontCli)
            .help("also write v, w, mask and scalars as standard NanoVDB grids"),

        // ---- what a run reports and writes besides its output ------------------------------------------------
        B("quiet", kCmdGenerate | kLines, G::Run)
            .flag([](Settings& s) -> bool& { return s.quiet; })
            .shortName('q')
            .fronts(kFrontCli)
            .help("no progress and no summary"),
        B("verbose", kCmdGenerate | kLines, G::Run)
            .flag([](Settings& s) -> bool& { return s.verbose; })
            .shortName('v')
            .fronts(kFrontCli)
            .help("print the device, mask statistics, timings, work counters and paging"),
        B("progress", kCmdExtract | kFrames | kCmdConvert, G::Run)
            .flag([](Settings& s) -> bool& { return s.progress; })
            .fronts(kFrontPython)
            .help("progress lines on a terminal, as the CLI shows them"),
        B("json", kCmdInfo, G::Run)
            .flag([](Settings& s) -> bool& { return s.json; })
            .fronts(kFrontCli)
            .help("print JSON for scripts"),
        B("list-devices", kFrames, G::Run)
            .flag([](Settings& s) -> bool& { return s.listDevices; })
            .fronts(kFrontCli)
            .help("print the Vulkan devices and exit"),
        B("stats-json", kCmdRender, G::Run)
            .text([](Settings& s) -> std::string& { return s.statsJson; })
            .metavar("FILE")
            .fronts(kFrontCli)
            .help("write the frame's work counters, memory plan and paging figures to this JSON file"),
        B("script", kCmdView, G::Run)
            .text([](Settings& s) -> std::string& { return s.script; })
            .metavar("FILE")
            .fronts(kFrontCli)
            .help("a file of events to run (orbit, set, wait, screenshot, ...; see the README)"),
        B("screenshot", kCmdView, G::Run)
            .text([](Settings& s) -> std::string& { return s.screenshot; })
            .metavar("FILE.png")
            .fronts(kFrontCli)
            .help("render until the frame converges, write it to this PNG and exit"),
        B("frame-log", kCmdView, G::Run)
            .text([](Settings& s) -> std::string& { return s.frameLog; })
            .metavar("FILE")
            .fronts(kFrontCli)
            .help("write one JSON line per presented frame to this file"),
        B("validation", kCmdView, G::Run)
            .flag([](Settings& s) -> bool& { return s.validation; })
            .fronts(kFrontCli)
            .help("Vulkan validation layers on; any message they report fails the run"),
        B("coarse-stride", kCmdView, G::Run)
            .custom(
                ParamType::Int,
                [](Settings& s, const std::vector<std::string>& v) {
                    const long long n = parseIntegerText(v[0]);
                    if (n != 1 && n != 2 && n != 4 && n != 8 && n != 16)
                        throw ParamError("must be 1, 2, 4, 8 or 16, got " + v[0].substr(0, 40));
                    s.coarseStride = int(n);
                },
                [](const Settings& s) { return std::optional<std::vector<std::string>>({std::to_string(s.coarseStride)}); })
            .metavar("N")
            .fronts(kFrontCli)
            .help("progressive refinement: the first pass after a change renders every Nth pixel in x and y"),
    };
}

}  // namespace

const std::vector<Param>& paramTable() {
    static const std::vector<Param> table = makeTable();
    return table;
}

}  // namespace pv
