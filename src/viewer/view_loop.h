// The viewer's frame loop: input and script events change the frame, progressive passes refine it, the window shows it.
#pragma once
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "render/progressive.h"
#include "viewer/live_input.h"
#include "viewer/presenter.h"
#include "viewer/script.h"
#include "viewer/ui.h"
#include "viewer/viewer.h"

struct GLFWwindow;

namespace pv {

class ViewLoop {
public:
    // `renderer` is replaced by a recomputed one when a live input parameter changes (the observer's radius).
    ViewLoop(const ViewerOptions& options, std::vector<ScriptStep> script, GLFWwindow* window, Presenter& presenter,
             std::unique_ptr<FrameRenderer>& renderer);
    // Runs until the window closes, the user or the script quits, or --screenshot is written.
    void run();
    // The validation messages of the renderers replaced so far.
    const std::vector<std::string>& replacedMessages() const { return replacedMessages_; }

private:
    using Clock = std::chrono::steady_clock;

    void followWindow();
    void mouseAndKeys();
    // Runs script steps until one needs more frames (a motion, a wait); returns false once the script quits.
    bool runScript();
    void act(const UiActions& a);
    // Renders this display frame's passes: a changed frame's coarsest pass alone, shown at once; else further
    // passes while they fit the frame budget. Returns the seconds spent.
    double refine(bool& interaction, int& passesRun);
    void logFrame(double frameSeconds, double renderSeconds, bool interaction, int passesRun);
    // The frame shown is the one asked for, refined to the end, and no recompute is under way.
    bool upToDate() const { return progressive_.converged() && refined_ == frame_ && !live_.running(); }
    // A live input parameter changed: the new scene is opened now (bad values fail here), its fields are computed
    // in the background (live_), and adoptInput swaps them in when they are ready.
    void changeInput(const InputOptions& in);
    void adoptInput();
    void explicitCamera();
    // A series: shows step k (frame_.time becomes its stored time); syncTime snaps a time set by flags to its step.
    void showStep(std::size_t k);
    void syncTime();
    // The role table's check of a file the viewer is about to write (`role` names the step or button).
    void checkWrite(const std::string& role, const std::string& path) const;
    // A camera motion from the mouse or the keys: one render/camera_control.h refuses is shown, the camera stays.
    void move(CameraSpec (*motion)(const CameraSpec&, double, double), double a, double b);
    void writeScreenshot(const std::string& path);
    void saveCamera(const std::string& path);
    std::string printCommand(const std::string& output);

    const ViewerOptions& opt_;
    GLFWwindow* window_;
    Presenter& presenter_;
    std::unique_ptr<FrameRenderer>& renderer_;
    InputOptions input_, shown_;  // the live input parameters asked for, and those of the renderer's fields
    LiveInput live_;
    std::chrono::steady_clock::time_point liveStart_;
    std::vector<std::string> replacedMessages_;
    ProgressiveFrame progressive_;
    RenderOptions frame_, refined_, home_;
    std::vector<ScriptStep> script_;
    std::size_t step_ = 0;
    int stepFrame_ = 0;  // frames of the current motion step done
    std::unique_ptr<AtomicFile> log_;  // --frame-log, published when run() ends well
    ViewStatus status_;
    UiPanels panels_;
    RadiusLimits radius_;
    std::string pendingScreenshot_, pendingCapture_;
    bool quit_ = false;
    int frames_ = 0, saved_ = 0;
    Clock::time_point start_, frameStart_;
    double passSeconds_ = 0;  // the last pass's time per pixel, for the frame budget
    const TimeAxis* times_ = nullptr;  // a series' times, null for a single field
    std::size_t timeStep_ = 0;
    bool playing_ = false;
    std::size_t prefetched_ = std::size_t(-1);  // the step whose bricks were last asked to be read ahead
};

}  // namespace pv
