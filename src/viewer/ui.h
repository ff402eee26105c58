// The viewer's Dear ImGui windows: the parameter panel, the overlay of frame figures, and the help panel.
#pragma once
#include <optional>
#include <string>

#include "render/frame_renderer.h"

namespace pv {

// What the overlay shows.
struct ViewStatus {
    std::string backend, device, input;
    int pass = 0, passes = 0, stride = 0;  // the refinement so far
    bool converged = false;
    double frameMs = 0;                    // the last display frame that rendered a pass: poll to present
    bool haveConverged = false;            // a frame converged since the start
    double convergedSeconds = 0;           // wall time from a frame's first pass to its last
    RenderStats work;                      // of the last converged frame
    PagingStats paging;                    // of the last pass (a paged container)
    std::string message;                   // the last action's outcome ("wrote view-1.png")
    const TimeAxis* times = nullptr;       // a time series' stored times (null: a single field)
    std::size_t step = 0;                  // the step shown
    bool playing = false;
    std::string command;                   // the last printed `pvcast render` command
};

// The radius slider's range: a container caps it at its mask dilation, dense input does not.
struct RadiusLimits {
    double defaultRadius = 1, maxRadius = 1;
    bool capped = false;
};

// What the user asked for this frame, besides parameter changes.
struct UiActions {
    bool screenshot = false, saveCamera = false, printCommand = false;
    bool reset = false, far = false, closeUp = false, quit = false;
    int stepBy = 0;            // a time series: go this many steps on (negative: back)
    long long toStep = -1;     // or to this step (the time slider)
    bool togglePlay = false;
    // The observer's panel: a new choice or radius (the fields are then recomputed in the background).
    std::optional<std::string> observer;
    std::optional<int> observerRadius;
};

// The observer's panel: the live input parameters as they are asked for now.
struct LiveControls {
    bool available = true;     // false for a converted input: its fields stay as they were converted
    std::string observer;      // none or optimal
    int radius = 2;
    bool recomputing = false;  // a recompute is under way
};

// Which windows are open.
struct UiPanels {
    bool parameters = true, help = false;
};

// Builds this frame's windows, editing `frame` in place; call between ImGui::NewFrame and ImGui::Render.
UiActions drawUi(RenderOptions& frame, const ViewStatus& status, const RadiusLimits& radius, UiPanels& panels,
                 const LiveControls& live);

// The keyboard shortcuts (also listed in the help panel), when ImGui does not want the keyboard.
UiActions shortcuts(UiPanels& panels);

}  // namespace pv
