// The viewer's background recompute after a live input parameter changed (the observer's radius): a renderer over
// the new scene, made resident for the frame shown on a worker thread while the old one keeps drawing.
#pragma once
#include <atomic>
#include <future>
#include <memory>
#include <vector>

#include "render/frame_renderer.h"

namespace pv {

class LiveInput {
public:
    explicit LiveInput(RendererOptions options) : options_(std::move(options)) {}
    // Cancels what still runs and waits for it (a cancelled recompute ends within one plane of its work).
    ~LiveInput();
    LiveInput(const LiveInput&) = delete;
    LiveInput& operator=(const LiveInput&) = delete;

    // Starts a renderer of `scene` and makes resident what `frame` needs (for a series: the step it shows, only).
    // A recompute still running is superseded: cancelled, and its result never shown.
    void start(Scene scene, const RenderOptions& frame);
    // Supersedes the recompute under way without starting another.
    void cancel();
    // Whether the latest start has not been taken yet.
    bool running() const { return current_.valid(); }
    // The latest start's renderer once it is ready, else null; rethrows its pv::Error (the start is then over).
    std::unique_ptr<FrameRenderer> take();

private:
    using Result = std::future<std::unique_ptr<FrameRenderer>>;
    struct Job {
        std::shared_ptr<std::atomic<bool>> stop;
        Result result;
    };
    void reap();  // forgets superseded jobs that have ended

    RendererOptions options_;
    std::shared_ptr<std::atomic<bool>> stop_;
    Result current_;
    std::vector<Job> superseded_;
};

}  // namespace pv
