// One display frame per iteration: events, script, ImGui, the frame's progressive passes, present, log.
#include "viewer/view_loop.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/atomic_file.h"
#include "core/error.h"
#include "render/camera_file.h"
#include "render/png_write.h"
#include "render/camera_control.h"

namespace pv {

namespace {

// A display frame that refines an unchanged view runs further passes while they fit this budget (a frame that
// shows a change runs its coarsest pass alone, so the change shows at once).
constexpr double kFrameBudget = 0.04;

double seconds(std::chrono::steady_clock::duration d) { return std::chrono::duration<double>(d).count(); }

// dolly in the shape of the other motions, for ViewLoop::move.
CameraSpec zoomBy(const CameraSpec& c, double factor, double) { return dolly(c, factor); }

// What a printed command writes: beside the command's file, never onto a screenshot of the same name.
std::string pngName(const std::string& path) { return path + ".png"; }

}  // namespace

ViewLoop::ViewLoop(const ViewerOptions& o, std::vector<ScriptStep> script, GLFWwindow* window, Presenter& presenter,
                   std::unique_ptr<FrameRenderer>& renderer)
    : opt_(o), window_(window), presenter_(presenter), renderer_(renderer), input_(o.input), shown_(o.input),
      live_(o.renderer), progressive_(o.coarseStride), frame_(o.frame), home_(o.frame), script_(std::move(script)) {
    // Through the atomic writer like every output: a log named after an input is refused (the role table has
    // checked it already; AtomicFile also refuses a file open for reading), and a write error fails the run.
    if (!o.frameLog.empty()) log_ = std::make_unique<AtomicFile>(o.frameLog);
    status_.backend = renderer->backend();
    status_.device = renderer->deviceName();
    radius_.defaultRadius = renderer->defaultRadius();
    radius_.capped = std::isfinite(renderer->maxRadius());
    radius_.maxRadius = radius_.capped ? renderer->maxRadius() : 0;
    pendingScreenshot_ = o.screenshot;
    times_ = renderer->times();
    if (times_) {
        showStep(frame_.time ? times_->nearest(*frame_.time) : 0);
        home_.time = frame_.time;
    }
    start_ = Clock::now();
}

void ViewLoop::changeInput(const InputOptions& in) {
    if (in.observer == input_.observer && in.observerRadius == input_.observerRadius) return;
    Scene scene = opt_.reopen(in);  // refuses a container, and what the observer cannot take, in one line
    input_ = in;
    char line[160];
    if (in.observer == shown_.observer && in.observerRadius == shown_.observerRadius) {
        live_.cancel();  // back to the fields shown: the recompute under way is dropped, nothing is computed
        std::snprintf(line, sizeof line, "observer %s, radius %d, as shown", in.observer.c_str(), in.observerRadius);
    } else {
        live_.start(std::move(scene), frame_);
        liveStart_ = Clock::now();
        std::snprintf(line, sizeof line, "recomputing the fields: observer %s, radius %d", in.observer.c_str(),
                      in.observerRadius);
    }
    status_.message = line;
}

// The new renderer replaces the old between display frames; the frame then refines again from its coarsest pass.
void ViewLoop::adoptInput() {
    std::unique_ptr<FrameRenderer> next;
    try {
        next = live_.take();
    } catch (const Error& e) {
        if (!script_.empty() || !opt_.screenshot.empty()) throw;
        status_.message = e.what();
        input_ = shown_;
        return;
    }
    if (!next) return;
    for (const std::string& m : renderer_->validationMessages()) replacedMessages_.push_back(m);
    renderer_ = std::move(next);
    shown_ = input_;
    times_ = renderer_->times();
    prefetched_ = std::size_t(-1);
    progressive_.restart();
    char line[200];
    std::snprintf(line, sizeof line, "observer %s, radius %d: fields recomputed in %.2f s", shown_.observer.c_str(),
                  shown_.observerRadius, seconds(Clock::now() - liveStart_));
    status_.message = line;
}

void ViewLoop::showStep(std::size_t k) {
    timeStep_ = std::min(k, times_->size() - 1);
    frame_.time = times_->times()[timeStep_];
}

void ViewLoop::syncTime() {
    if (times_ && frame_.time && *frame_.time != times_->times()[timeStep_]) showStep(times_->nearest(*frame_.time));
}

void ViewLoop::run() {
    while (!quit_ && !glfwWindowShouldClose(window_)) {
        const bool idle = upToDate() && step_ >= script_.size() && pendingScreenshot_.empty();
        // While the fields are recomputed, a refined frame has nothing to draw: wait for events a little, not spin.
        const bool waiting = live_.running() && progressive_.converged() && refined_ == frame_;
        if (idle) glfwWaitEventsTimeout(0.25);
        else if (waiting) glfwWaitEventsTimeout(0.02);
        else glfwPollEvents();
        const auto t0 = Clock::now();
        followWindow();
        ImGui_ImplVulkan_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        adoptInput();
        LiveControls live{!opt_.inputFixed, input_.observer, input_.observerRadius, live_.running()};
        UiActions a = drawUi(frame_, status_, radius_, panels_, live);
        const UiActions keys = shortcuts(panels_);
        a.reset |= keys.reset, a.far |= keys.far, a.closeUp |= keys.closeUp, a.screenshot |= keys.screenshot;
        a.saveCamera |= keys.saveCamera, a.printCommand |= keys.printCommand, a.quit |= keys.quit;
        a.stepBy += keys.stepBy, a.togglePlay ^= keys.togglePlay;
        mouseAndKeys();
        act(a);
        if (!runScript()) quit_ = true;
        syncTime();
        // Playing shows each step converged, then the next (wrapping at the end).
        if (times_ && playing_ && upToDate()) showStep((timeStep_ + 1) % times_->size());
        ImGui::Render();
        bool interaction = false;
        int passesRun = 0;
        const double renderSeconds = refine(interaction, passesRun);
        // Once a step is shown, the next one's bricks are read ahead (within the host cache) while the window idles.
        if (times_ && upToDate() && times_->size() > 1) {
            const std::size_t next = (timeStep_ + 1) % times_->size();
            if (prefetched_ != next) renderer_->prefetch(times_->times()[next]), prefetched_ = next;
        }
        status_.times = times_;
        status_.step = timeStep_;
        status_.playing = playing_;
        const bool capture = !pendingCapture_.empty();
        presenter_.present(progressive_.preview().data(), frame_.width, frame_.height, ImGui::GetDrawData(), capture);
        if (capture) {
            const VkExtent2D e = presenter_.capturedExtent();
            if (presenter_.captured().empty()) throw Error("this window's surface cannot be read back for a capture");
            writePng(pendingCapture_, int(e.width), int(e.height), presenter_.captured());
            status_.message = "captured the window to " + pendingCapture_;
            pendingCapture_.clear();
        }
        const double frameSeconds = seconds(Clock::now() - t0);
        if (passesRun > 0) status_.frameMs = frameSeconds * 1e3;
        logFrame(frameSeconds, renderSeconds, interaction, passesRun);
        if (!pendingScreenshot_.empty() && upToDate()) {
            writeScreenshot(pendingScreenshot_);
            pendingScreenshot_.clear();
            if (!opt_.screenshot.empty() && script_.empty()) quit_ = true;
        }
    }
    if (log_) log_->commit();
}

void ViewLoop::checkWrite(const std::string& role, const std::string& path) const { opt_.roles.checkWrite(role, path); }

void ViewLoop::move(CameraSpec (*motion)(const CameraSpec&, double, double), double a, double b) {
    explicitCamera();
    try {
        frame_.camera = motion(frame_.camera, a, b);
    } catch (const Error& e) {
        status_.message = e.what();
    }
}

// The frame is rendered at the window's framebuffer size, so it fills the window pixel for pixel.
void ViewLoop::followWindow() {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    if (w > 0 && h > 0) frame_.width = w, frame_.height = h;
}

void ViewLoop::explicitCamera() {
    if (!frame_.camera.position || !frame_.camera.target) {
        const Lattice& L = renderer_->lattice();
        frame_.camera = resolveCamera(frame_.camera, L.origin, L.upper());
    }
}

void ViewLoop::mouseAndKeys() {
    const ImGuiIO& io = ImGui::GetIO();
    const float dx = io.MouseDelta.x, dy = io.MouseDelta.y;
    const bool moved = (dx != 0 || dy != 0) && io.MouseDelta.x > -1e6f;
    if (!io.WantCaptureMouse) {
        if (moved && io.MouseDown[0] && !io.KeyShift) move(orbit, -0.3 * dx, 0.3 * dy);
        else if (moved && (io.MouseDown[1] || io.MouseDown[2] || (io.MouseDown[0] && io.KeyShift)))
            move(pan, dx / frame_.height, -dy / frame_.height);
        if (io.MouseWheel != 0) move(zoomBy, std::pow(1.15, io.MouseWheel), 0);
    }
    if (io.WantCaptureKeyboard) return;
    const double az = ImGui::IsKeyPressed(GLFW_KEY_LEFT) ? 5 : ImGui::IsKeyPressed(GLFW_KEY_RIGHT) ? -5 : 0;
    const double el = ImGui::IsKeyPressed(GLFW_KEY_UP) ? 5 : ImGui::IsKeyPressed(GLFW_KEY_DOWN) ? -5 : 0;
    if (az != 0 || el != 0) move(orbit, az, el);
    const bool in = ImGui::IsKeyPressed(GLFW_KEY_EQUAL) || ImGui::IsKeyPressed(GLFW_KEY_KP_ADD);
    const bool out = ImGui::IsKeyPressed(GLFW_KEY_MINUS) || ImGui::IsKeyPressed(GLFW_KEY_KP_SUBTRACT);
    if (in || out) move(zoomBy, in ? 1.15 : 1 / 1.15, 0);
}

void ViewLoop::act(const UiActions& a) {
    const Lattice& L = renderer_->lattice();
    if (a.reset) frame_.camera = home_.camera;
    if (a.far) frame_.camera = CameraSpec{}, frame_.camera.fovDeg = home_.camera.fovDeg;
    if (a.closeUp) frame_.camera = closeUpCamera(L.origin, L.upper()), frame_.camera.fovDeg = home_.camera.fovDeg;
    // The buttons' files are checked like the script's: a camera file called pvcast-view-2.pvcc stays as it is.
    try {
        if (a.screenshot) {
            const std::string name = "pvcast-view-" + std::to_string(++saved_) + ".png";
            checkWrite("the screenshot", name);
            pendingScreenshot_ = name;
        }
        if (a.saveCamera) saveCamera("pvcast-view-" + std::to_string(++saved_) + ".pvcc");
    } catch (const Error& e) {
        status_.message = e.what();
    }
    if (a.printCommand) {
        const std::string line = printCommand("pvcast-view.png");
        std::printf("%s\n", line.c_str());
        std::fflush(stdout);
        ImGui::SetClipboardText(line.c_str());
    }
    if (a.quit) quit_ = true;
    if (a.observer || a.observerRadius) {
        InputOptions in = input_;
        if (a.observer) in.observer = *a.observer;
        if (a.observerRadius) in.observerRadius = *a.observerRadius;
        try {
            changeInput(in);
        } catch (const Error& e) {
            status_.message = e.what();
        }
    }
    if (!times_) return;
    if (a.togglePlay) playing_ = !playing_;
    if (a.toStep >= 0) showStep(std::size_t(a.toStep));
    if (a.stepBy != 0)
        showStep(std::size_t(std::clamp<long long>((long long)timeStep_ + a.stepBy, 0, (long long)times_->size() - 1)));
}

bool ViewLoop::runScript() {
    while (step_ < script_.size()) {
        const ScriptStep& s = script_[step_];
        try {
            switch (s.kind) {
                case ScriptStep::Orbit:
                case ScriptStep::Zoom:
                case ScriptStep::Pan: {
                    // One part of the motion per frame: each is an interaction frame, as under a dragging mouse. A
                    // motion the camera cannot take fails the script on its line.
                    explicitCamera();
                    const double n = s.frames;
                    if (s.kind == ScriptStep::Orbit) frame_.camera = orbit(frame_.camera, s.a / n, s.b / n);
                    else if (s.kind == ScriptStep::Zoom) frame_.camera = dolly(frame_.camera, std::pow(s.a, 1 / n));
                    else frame_.camera = pan(frame_.camera, s.a / n, s.b / n);
                    if (++stepFrame_ == s.frames) stepFrame_ = 0, ++step_;
                    return true;
                }
                case ScriptStep::Set: {
                    const ViewState next = opt_.applyFlags(ViewState{frame_, input_}, s.args);
                    frame_ = next.frame;
                    changeInput(next.input);
                    break;
                }
                case ScriptStep::View: {
                    UiActions a;
                    a.reset = s.args[0] == "reset", a.far = s.args[0] == "far", a.closeUp = s.args[0] == "close-up";
                    act(a);
                    break;
                }
                case ScriptStep::Wait:
                    if (!upToDate()) return true;
                    break;
                case ScriptStep::Frames:
                    if (++stepFrame_ < s.frames) return true;
                    stepFrame_ = 0;
                    break;
                case ScriptStep::Screenshot:
                    if (!upToDate()) return true;
                    checkWrite("`screenshot`", s.args[0]);
                    writeScreenshot(s.args[0]);
                    break;
                case ScriptStep::Capture:
                    if (!pendingCapture_.empty()) return true;
                    checkWrite("`capture`", s.args[0]);
                    pendingCapture_ = s.args[0];
                    ++step_;
                    return true;  // written after this frame is shown
                case ScriptStep::SaveCamera:
                    checkWrite("`save-camera`", s.args[0]);
                    saveCamera(s.args[0]);
                    break;
                case ScriptStep::LoadCamera: frame_.camera = readPvcc(s.args[0]); break;
                case ScriptStep::PrintCommand:
                    checkWrite("`print-command`", s.args[0]);
                    writeFileAtomically(s.args[0], printCommand(pngName(s.args[0])) + "\n");
                    break;
                case ScriptStep::Time:
                    if (!times_) throw Error("time: this input is a single field, not a time series");
                    showStep(times_->nearest(s.a));
                    break;
                case ScriptStep::Play:
                    if (!times_) throw Error("play: this input is a single field, not a time series");
                    if (!upToDate()) return true;
                    if (stepFrame_ < s.frames) {
                        ++stepFrame_;
                        showStep((timeStep_ + 1) % times_->size());
                        return true;
                    }
                    stepFrame_ = 0;
                    break;
                case ScriptStep::Panel: panels_.parameters = s.args[0] == "on"; break;
                case ScriptStep::Help: panels_.help = s.args[0] == "on"; break;
                case ScriptStep::Quit: return false;
            }
        } catch (const Error& e) {
            throw Error(opt_.script + ":" + std::to_string(s.line) + ": " + e.what());
        }
        ++step_;
    }
    return true;
}

double ViewLoop::refine(bool& interaction, int& passesRun) {
    const auto t0 = Clock::now();
    interaction = !(refined_ == frame_) || progressive_.passesDone() == 0;
    if (!interaction && progressive_.converged()) return 0;
    try {
        do {
            if (interaction) frameStart_ = t0;
            const auto tp = Clock::now();
            const FrameStats st = progressive_.step(*renderer_, frame_);
            refined_ = frame_;
            ++passesRun;
            const PixelSubset done{progressive_.lastStride()};
            const double pixels = double(done.width(frame_.width)) * double(done.height(frame_.height));
            passSeconds_ = seconds(Clock::now() - tp) / std::max(pixels, 1.0);
            status_.paging = st.paging;
        } while (!interaction && !progressive_.converged() &&
                 seconds(Clock::now() - t0) + passSeconds_ * double(frame_.width) * frame_.height /
                                                   double(progressive_.nextStride() * progressive_.nextStride()) <
                     kFrameBudget);
    } catch (const Error& e) {
        // A parameter the frame API refuses (in a script: fail; interactively: say so and keep the last frame).
        if (!script_.empty() || !opt_.screenshot.empty()) throw;
        status_.message = e.what();
        frame_ = refined_;
    }
    status_.pass = progressive_.passesDone();
    status_.passes = progressive_.passes();
    status_.stride = progressive_.lastStride();
    status_.converged = progressive_.converged();
    if (status_.converged && passesRun > 0) {
        status_.haveConverged = true;
        status_.convergedSeconds = seconds(Clock::now() - frameStart_);
        status_.work = progressive_.work();
    }
    return seconds(Clock::now() - t0);
}

void ViewLoop::logFrame(double frameSeconds, double renderSeconds, bool interaction, int passesRun) {
    ++frames_;
    if (!log_) return;
    char line[400];
    std::snprintf(line, sizeof line,
                  "{\"frame\": %d, \"t\": %.4f, \"frame_ms\": %.3f, \"render_ms\": %.3f, \"passes_run\": %d, \"pass\": %d, "
                  "\"passes\": %d, \"stride\": %d, \"interaction\": %s, \"converged\": %s",
                  frames_, seconds(Clock::now() - start_), frameSeconds * 1e3, renderSeconds * 1e3, passesRun, status_.pass,
                  status_.passes, status_.stride, interaction ? "true" : "false", status_.converged ? "true" : "false");
    std::string text = line;
    if (times_) {
        std::snprintf(line, sizeof line, ", \"time\": %.9g, \"step\": %zu", times_->times()[timeStep_], timeStep_);
        text += line;
    }
    if (status_.converged && passesRun > 0) {
        std::snprintf(line, sizeof line, ", \"converged_s\": %.4f, \"ray_s\": %.4f", status_.convergedSeconds, status_.work.seconds);
        text += line;
    }
    text += "}\n";
    log_->write(text.data(), text.size());
}

void ViewLoop::writeScreenshot(const std::string& path) {
    const Image& img = progressive_.image();
    writePng(path, img.width, img.height, img.rgba);
    status_.message = "wrote " + path;
    if (!opt_.quiet) std::printf("wrote %dx%d frame to %s\n", img.width, img.height, path.c_str());
}

void ViewLoop::saveCamera(const std::string& path) {
    // Resolved on the side: the frame itself (and its refinement) stays as it is.
    const Lattice& L = renderer_->lattice();
    writePvcc(path, resolveCamera(frame_.camera, L.origin, L.upper()));
    status_.message = "saved the camera to " + path;
}

std::string ViewLoop::printCommand(const std::string& output) {
    status_.command = opt_.renderCommand(ViewState{frame_, shown_}, output);
    return status_.command;
}

}  // namespace pv
