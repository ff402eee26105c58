// Parses pvcast's command line (CLI11) into a plain Command struct that the subcommands run and tests inspect.
#pragma once
#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "input/input.h"
#include "render/frame_renderer.h"
#include "render/render_options.h"

namespace pv {

struct Command {
    enum Kind { None, Generate, Extract, Render, Convert, Info, View } kind = None;
    InputOptions in;
    std::string output;
    RenderOptions render;
    double tolerance = 1e-5;  // extract: residual at which subdivision stops
    bool allTimes = false;    // extract: every step of a time series, with track ids
    bool quiet = false;
    bool verbose = false;
    // convert
    std::string nan = "refuse";   // or "zero"
    std::string exportNanoVdb;    // also write standard NanoVDB grids here
    int zstdLevel = 3;
    bool timeSeries = false;      // the input names 2D frames (glob, list or @file)
    // info
    bool json = false;
    // render
    std::string backend = "auto";  // vulkan, cpu or auto (Vulkan when a device opens, else the CPU)
    std::string device;            // Vulkan device index or name substring
    bool listDevices = false;
    double vramBudgetMiB = 0;      // device memory for bricks, topology and buffers; 0 = from the device heap
    double hostCacheMiB = 256;     // decoded bricks kept on the host between loads (out-of-core)
    std::string statsJson;         // render: write paging and work counters here
    std::string cameraFile;        // render, view: a ParaView camera file (.pvcc) giving the camera
    // view
    std::string script;            // scripted events instead of (or before) interaction
    std::string screenshot;        // render until the frame converges, write it here and exit
    std::string frameLog;          // one JSON line per presented frame
    bool validation = false;       // Vulkan validation layers on both devices; their messages fail the run
    int coarseStride = 4;          // progressive refinement: the first pass renders every Nth pixel in x and y
};

class CommandLine {
public:
    CommandLine();
    // Throws CLI::ParseError (including CLI::CallForHelp) on bad or help requests.
    Command parse(int argc, const char* const* argv);
    // Render flags (as `pvcast render` takes them) applied to base's render options: what the viewer's `set` event
    // does. Throws CLI::ParseError like parse().
    Command parseOnto(const Command& base, const std::vector<std::string>& renderFlags);
    // Prints CLI11's message for a parse error and returns the exit code.
    int exit(const CLI::Error& e) { return app_.exit(e); }

private:
    // The input, camera, tube and backend options render and view share (view takes every render option but -o).
    void addRenderOptions(CLI::App* sub);
    void parseColouring(RenderOptions& r) const;

    CLI::App app_;
    Command cmd_;
    std::vector<double> dims_, spacing_, origin_, camPos_, camTarget_, camUp_, background_;
    std::string filter_ = "on", skip_, tubes_ = "cylinder", dvr_ = "off";
    std::string colorBy_ = "class", colormap_ = "viridis", dvrColormap_ = "ramp", show_ = "cores,bifurcations";
    std::vector<double> colorRange_;
    CLI::App* generate_ = nullptr;
    CLI::App* extract_ = nullptr;
    CLI::App* render_ = nullptr;
    CLI::App* convert_ = nullptr;
    CLI::App* info_ = nullptr;
    CLI::App* view_ = nullptr;
};

// Runs a parsed command; returns the process exit code. Throws pv::Error on failure.
int runCommand(const Command& cmd);

// The frame a render or view command asks for: its render options, with the camera of its --camera file.
RenderOptions frameOptions(const Command& c);
// The renderer a render or view command opens: backend, device, budgets, progress and verbosity.
RendererOptions rendererOptions(const Command& c);
// `pvcast view` (cli/view_command.cpp); one line saying so when pvcast was built without the viewer.
int runView(const Command& c);
// The `pvcast render` command line that renders frame `o` of c's input, on c's backend, into `output`.
std::string renderCommandLine(const Command& c, const RenderOptions& o, const std::string& output);
// Frame `current` with render flags applied (`set --min-swirl 0.5`); throws pv::Error with CLI11's message.
RenderOptions applyRenderFlags(const Command& c, const RenderOptions& current, const std::vector<std::string>& flags);

}  // namespace pv
