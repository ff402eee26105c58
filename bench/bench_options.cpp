// The CLI11 definitions of the benchmarks' options and what --quick changes of them.
#include "bench_options.h"

#include <CLI/CLI.hpp>

#include <filesystem>

namespace pvbench {

namespace {

// A number of at least lo (each element of a list option).
CLI::Validator atLeast(double lo) {
    char name[32];
    std::snprintf(name, sizeof name, ">= %g", lo);
    return CLI::Validator(
        [lo, name = std::string(name)](std::string& s) -> std::string {
            double v = 0;
            if (!CLI::detail::lexical_cast(s, v) || !(v >= lo)) return "must be " + name + ", got " + s;
            return {};
        },
        name);
}

// --quick's value for an option the command line did not set.
template <class T>
void quickDefault(const CLI::App& app, const char* option, T& field, const T& value) {
    if (app.count(option) == 0) field = value;
}

// --dims N of the N^3 analytic data sets and --size, the image edge: the two sizes most benches share.
void addSizes(CLI::App& app, int& dims, int& size) {
    app.add_option("--dims", dims, "grid edge N of the N^3 analytic data sets")->check(atLeast(8));
    app.add_option("--size", size, "image edge in pixels")->check(atLeast(8));
}

void addTiming(CLI::App& app, Timing& t) {
    app.add_option("--repeat", t.repeat, "frames per configuration at least")->check(atLeast(1));
    app.add_option("--long", t.longSeconds, "a configuration whose first frame exceeds SECONDS runs once")
        ->check(atLeast(0));
    app.add_option("--min-seconds", t.minSeconds,
                   "a shorter configuration repeats (up to " + std::to_string(t.maxRepeat) +
                       " frames) until its frames add up to S")
        ->check(atLeast(0));
}

// --quick's timing: 3 repeats, frames over 2 s once, short ones repeated to 0.5 s.
void quickTiming(const CLI::App& app, Timing& t) {
    quickDefault(app, "--repeat", t.repeat, 3);
    quickDefault(app, "--long", t.longSeconds, 2.0);
    quickDefault(app, "--min-seconds", t.minSeconds, 0.5);
}

// "NAME=GLOB:DT" of --time-series.
Table1Options::Series seriesOf(const std::string& spec) {
    const std::size_t eq = spec.find('='), colon = spec.rfind(':');
    double dt = 0;
    if (eq == std::string::npos || colon == std::string::npos || colon < eq ||
        !CLI::detail::lexical_cast(spec.substr(colon + 1), dt) || !(dt > 0))
        throw CLI::ValidationError("--time-series", "wants NAME=GLOB:DT with DT > 0, got " + spec);
    return {spec.substr(0, eq), spec.substr(eq + 1, colon - eq - 1), dt};
}

template <class Options>
void define(CLI::App& app, Options& o);

template <>
void define(CLI::App& app, Table1Options& o) {
    app.description("The paper's Table 1 on this machine: baseline extraction, filter precompute and far/close-up "
                    "frame times per skip mode, for the CPU (dense and sparse) and Vulkan backends; JSON on stdout.");
    app.add_option("--datasets,--dataset", o.datasets, "analytic data sets, comma-separated")->delimiter(',');
    addSizes(app, o.dims, o.size);
    addTiming(app, o.timing);
    auto* series = app.add_option_function<std::vector<std::string>>(
        "--time-series",
        [&o](const std::vector<std::string>& specs) {
            for (const auto& s : specs) o.series.push_back(seriesOf(s));
        },
        "also bench 2D frames stacked into space-time, NAME=GLOB:DT (e.g. cylinder=DIR/loc-*.txt:0.015625); "
        "may repeat");
    series->type_name("NAME=GLOB:DT");
    app.add_option_function<std::vector<std::string>>(
           "--volume",
           [&o](const std::vector<std::string>& specs) {
               for (const auto& spec : specs) {
                   const std::size_t eq = spec.find('=');
                   if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
                       throw CLI::ValidationError("--volume", "wants NAME=PATH, got " + spec);
                   o.series.push_back({spec.substr(0, eq), spec.substr(eq + 1), 0.0});
               }
           },
           "also bench a simulated 3D field, NAME=PATH (e.g. sphere=DIR/wake-002.500.txt); may repeat")
        ->type_name("NAME=PATH");
    app.add_flag_callback("--no-sparse", [&o] { o.sparse = false; }, "leave out the CPU sparse (.pvb) column");
    app.add_flag_callback("--no-vulkan", [&o] { o.vulkan = false; }, "leave out the Vulkan column");
    app.add_option("--tmp", o.tmp, "directory for the converted containers");
    auto* quick = app.add_flag("--quick", "64^3, 128x128, 3 repeats, --long 2, --min-seconds 0.5 (explicit options win)");
    app.callback([&app, &o, quick] {
        // Quick mode shrinks what costs time (the skip-none frames grow with pixels x grid edge), not the columns.
        if (!*quick) return;
        quickDefault(app, "--dims", o.dims, 64);
        quickDefault(app, "--size", o.size, 128);
        quickTiming(app, o.timing);
    });
}

template <>
void define(CLI::App& app, AdaptiveOptions& o) {
    app.description("Adaptive empty-space skipping on the CPU: speed-up against active fraction, viewport and grid "
                    "scaling, image quality against ray step; JSON on stdout.");
    app.add_option("--sections", o.sections, "what to run, comma-separated")
        ->delimiter(',')
        ->check(CLI::IsMember({"radius", "viewport", "grid", "quality"}));
    app.add_option("--sweep-datasets", o.sweepSets, "data sets of the radius sweep and the quality runs")->delimiter(',');
    app.add_option("--scale-dataset", o.scaleSet, "data set of the viewport and grid scaling");
    app.add_option("--dims", o.dims, "grid edge of the sweeps and the viewport scaling")->check(atLeast(8));
    app.add_option("--size", o.size, "image edge of the radius sweep, grid scaling and quality runs")->check(atLeast(8));
    app.add_option("--radii", o.radii, "tube radii (= mask dilation) in voxels")->delimiter(',')->check(atLeast(0));
    app.add_option("--viewports", o.viewports, "image edges of the viewport scaling")->delimiter(',')->check(atLeast(8));
    app.add_option("--grids", o.grids, "grid edges of the grid scaling")->delimiter(',')->check(atLeast(8));
    app.add_option("--steps", o.steps, "ray steps in voxels of the quality runs")->delimiter(',')->check(atLeast(0.01));
    app.add_option("--reference-step", o.refStep, "ray step in voxels of the quality reference")->check(atLeast(0.01));
    addTiming(app, o.timing);
    auto* quick = app.add_flag("--quick", "64^3 sweeps at 128x128, radii up to 8, viewports up to 512, grids up to 128, "
                                          "3 repeats, --long 2, --min-seconds 0.5 (explicit options win)");
    app.callback([&app, &o, quick] {
        if (!*quick) return;
        quickDefault(app, "--dims", o.dims, 64);
        quickDefault(app, "--size", o.size, 128);
        quickDefault(app, "--radii", o.radii, {0.5, 1, 2, 4, 8});
        quickDefault(app, "--viewports", o.viewports, {128, 256, 512});
        quickDefault(app, "--grids", o.grids, {32, 64, 128});
        quickTiming(app, o.timing);
    });
}

template <>
void define(CLI::App& app, FoundationOptions& o) {
    app.description("Foundation benchmark: mask, extraction and CPU render with the filter on and off per data set; "
                    "JSON on stdout.");
    auto* one = app.add_option_function<std::string>(
        "--dataset", [&o](const std::string& name) { o.datasets = {name}; }, "one data set (default: stuart)");
    app.add_flag("--all", o.all, "every analytic data set")->excludes(one);
    addSizes(app, o.dims, o.size);
    app.add_option("--repeat", o.repeat, "medians of K runs; renders: fastest of at least K frames")->check(atLeast(1));
    app.add_flag("--mask-only", o.maskOnly,
                 "only the mask: its stages (face flags, cells, dilation) and the whole mask with and without the "
                 "strength criterion");
}

template <>
void define(CLI::App& app, TubesOptions& o) {
    app.description("Tube fidelity benchmark: the issue's tornado view and close-ups, the sphere wake, and the analytic "
                    "fields against their exact lines, rendered with the cubic and the trilinear reconstruction (and "
                    "by --before, an older pvcast); pixels outside the tubes, holes, frame times; then the explicit "
                    "lines of Stuart and the moving center (w = a, b) against their exact lines with either "
                    "reconstruction; JSON on stdout, images and side-by-side PNGs in --out.");
    app.add_option("--before", o.before, "an older pvcast binary rendering the same views (its -v frame time and PNG)");
    app.add_option("--sphere", o.sphere, "the sphere wake: a Gerris points file or .pvb of ./run dataset sphere");
    app.add_option("--out", o.out, "directory for the PNGs")->capture_default_str();
    app.add_option("--repeat", o.repeat, "frames per configuration; the fastest counts")->check(atLeast(1));
    app.add_flag("--quick", o.quick, "the tornado 128^3 views only, the line accuracy at 64^3 and 32^3");
}

template <>
void define(CLI::App& app, ConvertBenchOptions& o) {
    app.description("Converter benchmark: raw float32 inputs on disk converted to .pvb; throughput, peak RSS and the "
                    "time of each pass as JSON on stdout.");
    app.add_option("--dataset", o.dataset, "analytic data set written as the raw input (tornado, abc, ...)");
    app.add_option("--sizes", o.sizes, "grid edges, comma-separated")->delimiter(',')->check(atLeast(8));
    app.add_option("--dir", o.dir, "directory for the raw inputs and containers");
}

template <>
void define(CLI::App& app, OutOfCoreOptions& o) {
    app.description("Out-of-core benchmark: tornado containers rendered in-core and through brick pools of fixed "
                    "size, each frame in its own pvcast process; JSON on stdout or to --json.");
    app.add_option("--sizes", o.sizes, "grid edges of the tornado containers, comma-separated")
        ->delimiter(',')
        ->check(atLeast(8));
    app.add_option("--pools", o.pools, "brick pools in MiB, comma-separated (each beside an in-core frame)")
        ->delimiter(',')
        ->check(atLeast(0.01));
    app.add_option_function<int>(
           "--size", [&o](int n) { o.width = o.height = n; }, "image edge in pixels (default 1000)")
        ->check(atLeast(8));
    app.add_option("--backend", o.backend, "pvcast's --backend")->check(CLI::IsMember({"cpu", "vulkan"}));
    app.add_option("--dir", o.dir, "directory for the containers and the frames");
    app.add_flag("--keep", o.keep, "keep the containers (and reuse ones already there)");
    app.add_option("--json", o.json, "write the JSON to this file instead of stdout");
    auto* quick = app.add_flag("--quick", "sizes 128,256, pools 8,32, 400x400 (explicit options win)");
    app.callback([&app, &o, quick] {
        if (!*quick) return;
        quickDefault(app, "--sizes", o.sizes, {128, 256});
        quickDefault(app, "--pools", o.pools, {8, 32});
        if (app.count("--size") == 0) o.width = o.height = 400;
    });
}

template <>
void define(CLI::App& app, SkipParityOptions& o) {
    app.description("Diagnostic: renders each data set with --skip none, mask and hdda on the CPU and explains each "
                    "pixel where they differ.");
    app.add_option("--dataset", o.datasets, "a data set; may repeat (default: every analytic data set)");
    addSizes(app, o.dims, o.size);
}

template <>
void define(CLI::App& app, ExportFieldsOptions& o) {
    app.description("Writes a data set's v and w as raw float32 (x fastest, xyz interleaved) for the VTK peer and "
                    "prints JSON with the lattice; --extract also times pvcast's extraction and writes its lines.");
    app.add_option("--dataset", o.dataset, "analytic data set");
    app.add_option("--dims", o.dims, "grid edge N of the N^3 data set")->check(atLeast(8));
    app.add_option("--out", o.out, "directory for NAME-N-v.f32, NAME-N-w.f32 and NAME-N-lines.json");
    app.add_flag("--extract", o.extract, "time face flags + subdivision and write the lines");
    app.add_option("--repeat", o.repeat, "--extract: the median of K runs")->check(atLeast(1));
}

template <>
void define(CLI::App& app, FramesOptions& o) {
    app.description("Frame API benchmark: the first and second frame of one FrameRenderer session against a fresh "
                    "session's, per backend, in-core and paged; JSON on stdout.");
    app.add_option("--dataset", o.dataset, "analytic data set converted for the run");
    app.add_option("--dims", o.dims, "grid nodes per axis")->check(CLI::Range(8, 2048));
    app.add_option("--size", o.size, "frame width and height in pixels")->check(CLI::Range(8, 8192));
    app.add_option("--backends", o.backends, "cpu, vulkan")->delimiter(',')->check(CLI::IsMember({"cpu", "vulkan"}));
    app.add_option("--paged-fraction", o.pagedFraction, "pool size of the paged rows, as a share of the bricks")
        ->check(CLI::Range(0.01, 0.99));
    app.add_option("--device", o.device, "Vulkan device index or name substring");
}

// The parser of Options bound to `o`: every option's default shown in --help, a bad command line reported in one
// line ("pvcast-bench-table1: error: --dims: must be >= 8, got 4 (see --help)").
template <class Options>
void build(CLI::App& app, Options& o) {
    app.option_defaults()->always_capture_default();
    app.failure_message([](const CLI::App* a, const CLI::Error& e) {
        return std::filesystem::path(a->get_name()).filename().string() + ": error: " + e.what() + " (see --help)\n";
    });
    define(app, o);
}

}  // namespace

template <class Options>
Options parseOptions(int argc, const char* const* argv) {
    Options o;
    CLI::App app;
    build(app, o);
    app.parse(argc, argv);
    return o;
}

template <class Options>
bool commandLine(int argc, const char* const* argv, Options& out, int& exitCode) {
    Options o;
    CLI::App app;
    build(app, o);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        exitCode = app.exit(e);
        return false;
    }
    out = o;
    return true;
}

#define PV_BENCH_OPTIONS(O)                                      \
    template O parseOptions<O>(int, const char* const*); \
    template bool commandLine<O>(int, const char* const*, O&, int&);
PV_BENCH_OPTIONS(Table1Options)
PV_BENCH_OPTIONS(AdaptiveOptions)
PV_BENCH_OPTIONS(FoundationOptions)
PV_BENCH_OPTIONS(ConvertBenchOptions)
PV_BENCH_OPTIONS(OutOfCoreOptions)
PV_BENCH_OPTIONS(SkipParityOptions)
PV_BENCH_OPTIONS(ExportFieldsOptions)
PV_BENCH_OPTIONS(FramesOptions)
PV_BENCH_OPTIONS(TubesOptions)
#undef PV_BENCH_OPTIONS

}  // namespace pvbench
