// Everything a front end can set for one run: the field, how lines are found, how frames look and are rendered.
#pragma once
#include <string>

#include "input/input.h"
#include "render/frame_renderer.h"
#include "render/render_options.h"

namespace pv {

// The values the parameter table (input/params.h) reads and writes. Every default is the initializer here (or in
// the structs it holds), so the table, the CLI's help, Python's docstrings and the printed commands all show the
// same defaults.
struct Settings {
    InputOptions in;
    bool timeSeries = false;       // the input names 2D frames (glob, list or @file)
    RenderOptions render;          // the frame; also radius, min-swirl and min-strength for extract and convert
    double tolerance = 1e-5;       // extract: relative residual at which subdivision stops
    bool allTimes = false;         // extract: every step of a time series, tracked, with a .vtk.series
    // convert
    std::string nan = "refuse";    // or "zero"
    std::string exportNanoVdb;     // also write standard NanoVDB grids here
    int zstdLevel = 3;
    // the renderer
    std::string backend = "auto";  // vulkan, cpu or auto (Vulkan when a device opens, else the CPU)
    std::string device;            // Vulkan device index or name substring
    double vramBudgetMiB = 0;      // device memory for bricks, topology and buffers; 0 = from the device heap
    double hostCacheMiB = 256;     // decoded bricks kept on the host between loads (out-of-core)
    std::string cameraFile;        // render, view: a ParaView camera file (.pvcc) giving the camera
    // what a run reports and writes besides its output
    bool quiet = false;
    bool verbose = false;
    bool progress = false;         // Python: progress lines on a terminal (the CLI shows them unless --quiet)
    bool json = false;             // info
    bool listDevices = false;
    std::string statsJson;         // render: write paging and work counters here
    // view
    std::string script;            // scripted events instead of (or before) interaction
    std::string screenshot;        // render until the frame converges, write it here and exit
    std::string frameLog;          // one JSON line per presented frame
    bool validation = false;       // Vulkan validation layers on both devices; their messages fail the run
    int coarseStride = 4;          // progressive refinement: the first pass renders every Nth pixel in x and y
    // --filter off is --skip none; kept apart so that the two can be checked against each other
    bool filterOff = false;
};

// The frame the settings ask for: their render options, with the camera of their --camera file. A time given for a
// data set is its generator's parameter, not a frame's step; one given for a single field is refused.
RenderOptions frameOptions(const Settings& s);

// The renderer they ask for: backend, device, budgets and progress (no log or note callbacks: front ends add those).
RendererOptions rendererOptions(const Settings& s);

}  // namespace pv
