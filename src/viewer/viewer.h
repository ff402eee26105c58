// pvcast's interactive viewer: a GLFW window showing frames of the frame API, refined progressively, with live
// parameters (Dear ImGui), camera control, ParaView camera files, screenshots and a scripted mode for tests.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "core/file_roles.h"
#include "input/input.h"
#include "render/frame_renderer.h"

namespace pv {

// What the viewer changes as it runs: the frame, and the input's live parameters (params.h liveInput: --observer,
// --observer-radius), whose change recomputes the fields in the background.
struct ViewState {
    RenderOptions frame;
    InputOptions input;
};

struct ViewerOptions {
    Scene scene;
    RendererOptions renderer;  // how frames are rendered: the same as `pvcast render` with the same options
    RenderOptions frame;       // the first frame; its size is the window's
    std::string script;        // events to run (viewer/script.h); empty: interactive only
    std::string screenshot;    // render until converged, write the frame here, exit
    std::string frameLog;      // one JSON line per presented frame, published (atomically) when the viewer ends
    // The command's files (core/file_roles.h): every file the viewer writes (the script's screenshots, captures,
    // cameras and commands, the panel's buttons) is checked against it and refused when it is an input or a
    // standing output. The viewer adds the script (an input), the frame log and the screenshot (outputs) itself.
    FileRoles roles;
    bool validation = false;   // validation layers on the presenting device (and, via `renderer`, the renderer's)
    int coarseStride = 4;      // progressive refinement's first pass (render/progressive.h)
    bool verbose = false, quiet = false;
    InputOptions input;        // what `scene` was opened from
    bool inputFixed = false;   // a converted input: its live parameters cannot change (reopen refuses them)
    // The command line knows its flags: the `pvcast render` command that renders a state's frame into a file, and a
    // state with render flags applied (the script's `set` event; throws pv::Error on a bad flag).
    std::function<std::string(const ViewState&, const std::string& output)> renderCommand;
    std::function<ViewState(const ViewState&, const std::vector<std::string>& flags)> applyFlags;
    // The scene of the input with other live parameters (input/scene.h reopenScene); throws pv::Error.
    std::function<Scene(const InputOptions&)> reopen;
};

// Opens the window and runs until it is closed, the script quits or the screenshot is written; returns the exit
// code. Throws pv::Error when there is no display, no surface support, or a validation message was reported.
int runViewer(const ViewerOptions& options);

}  // namespace pv
