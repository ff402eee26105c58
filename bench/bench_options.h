// The command-line options of every benchmark executable as plain structs, parsed by CLI11 (bench_options.cpp).
// --quick changes only what the command line did not set, in any order.
#pragma once
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace pvbench {

// How often each configuration is timed. Every one runs `repeat` times, and a short one keeps running (up to
// `maxRepeat`) until its frames add up to `minSeconds`: the median of two millisecond frames on a shared two-core
// machine moves ratios between runs far more than a longer sample does. A configuration whose first frame took
// longer than `longSeconds` runs once: noise is small against such a frame, and repeating the skip-none frames
// would multiply a full run's hours. A configuration's time is its fastest frame: noise on a shared machine only
// ever slows a frame down, and a neighbour's burst can hit two of three frames.
struct Timing {
    int repeat = 3;
    double longSeconds = 1e30;
    double minSeconds = 0;
    int maxRepeat = 15;
    std::string describe() const {
        char b[256];
        std::snprintf(b, sizeof b,
                      "fastest of at least %d frames (more, up to %d, until a configuration's frames add up to %g s), "
                      "configurations interleaved round-robin",
                      repeat, std::max(repeat, maxRepeat), minSeconds);
        std::string s = b;
        if (longSeconds < 1e29) {
            std::snprintf(b, sizeof b, "; frames over %g s run once", longSeconds);
            s += b;
        }
        return s;
    }
};

inline std::string defaultTempDir() { return std::filesystem::temp_directory_path().string(); }

// pvcast-bench-table1
struct Table1Options {
    std::vector<std::string> datasets{"stuart", "borromean", "tornado", "moving-center", "abc"};
    // Simulated 2D flows, stacked into space-time: NAME=GLOB:DT (e.g. the cylinder data set's frames), and
    // simulated 3D volumes: NAME=PATH, dt 0 (e.g. a step of the sphere data set).
    struct Series {
        std::string name, glob;
        double dt;
    };
    std::vector<Series> series;
    int dims = 128;
    int size = 1000;  // the paper's 1000 x 1000
    Timing timing{3, 10, 1.0};  // frames slower than 10 s run once; short ones repeat to 1 s
    bool sparse = true, vulkan = true;
    std::string tmp = defaultTempDir();
};

// pvcast-bench-adaptive
struct AdaptiveOptions {
    std::vector<std::string> sections{"radius", "viewport", "grid", "quality"};
    std::vector<std::string> sweepSets{"stuart", "tornado"};
    std::string scaleSet = "stuart";
    int dims = 128;
    int size = 512;  // image edge for the radius sweep, grid scaling and quality runs
    std::vector<double> radii{0.5, 1, 2, 4, 8, 16};  // tube radius (= mask dilation) in voxels
    std::vector<int> viewports{256, 512, 1024, 2048};
    std::vector<int> grids{64, 128, 256, 512};
    std::vector<double> steps{0.25, 0.5, 1, 2};
    double refStep = 0.25;
    Timing timing{3, 10, 1.0};
    bool wants(const std::string& section) const {
        return std::find(sections.begin(), sections.end(), section) != sections.end();
    }
};

// pvcast-bench-foundation
struct FoundationOptions {
    std::vector<std::string> datasets{"stuart"};
    bool all = false;  // every generator instead of `datasets`
    int dims = 128;
    int size = 512;
    int repeat = 3;
    bool maskOnly = false;  // the mask's stages only, with and without the strength criterion; no extraction, no renders
};

// pvcast-bench-convert
struct ConvertBenchOptions {
    std::string dataset = "tornado";
    std::vector<int> sizes{128, 256};
    std::string dir = defaultTempDir();
};

// pvcast-bench-outofcore
struct OutOfCoreOptions {
    std::vector<int> sizes{256, 512};
    std::vector<double> pools{64, 256};  // MiB of bricks
    int width = 1000, height = 1000;
    std::string backend = "cpu";
    std::string dir = defaultTempDir();
    bool keep = false;
    std::string json;  // empty: stdout
};

// pvcast-skip-parity
struct SkipParityOptions {
    std::vector<std::string> datasets;  // empty: every generator
    int dims = 64;
    int size = 160;
};

// pvcast-export-fields
struct ExportFieldsOptions {
    std::string dataset = "stuart";
    std::string out = ".";
    int dims = 128;
    int repeat = 3;
    bool extract = false;
};

// pvcast-bench-frames
struct FramesOptions {
    std::string dataset = "tornado";
    int dims = 256;
    int size = 512;
    std::vector<std::string> backends{"cpu", "vulkan"};
    double pagedFraction = 0.35;  // the paged rows' pool holds this share of the bricks
    std::string device;
};

// pvcast-bench-tubes
struct TubesOptions {
    std::string before;            // an older pvcast binary to render the same views with (empty: none)
    std::string sphere;            // the sphere data set's wake step (a Gerris points file or a .pvb), optional
    std::string out = ".";         // where the images go
    int repeat = 3;                // frames per configuration, fastest counts
    bool quick = false;            // tornado 128^3 views only; the line accuracy at 64^3 (Stuart) and 32^3
};

// Parses a benchmark's command line (argv[0] is the program) into its options. Throws CLI11's errors, all
// std::exceptions, with CLI11's message: a bad value, an unknown option, and --help (CLI::CallForHelp) alike.
template <class Options>
Options parseOptions(int argc, const char* const* argv);

// What a benchmark's main calls: true with `out` filled, or false after printing --help's text or the one-line
// error, with the exit code in `exitCode` (0 after --help).
template <class Options>
bool commandLine(int argc, const char* const* argv, Options& out, int& exitCode);

}  // namespace pvbench
