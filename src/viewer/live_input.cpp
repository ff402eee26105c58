// A worker thread per recompute, cancelled through core/cancel.h when the next one supersedes it.
#include "viewer/live_input.h"

#include <chrono>

#include "core/cancel.h"

namespace pv {

namespace {

bool ready(const std::future<std::unique_ptr<FrameRenderer>>& f) {
    return f.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
}

}  // namespace

LiveInput::~LiveInput() {
    if (stop_) stop_->store(true);
    for (Job& j : superseded_) j.stop->store(true);
    if (current_.valid()) current_.wait();
    for (Job& j : superseded_) j.result.wait();
}

void LiveInput::cancel() {
    if (current_.valid()) {
        stop_->store(true);
        superseded_.push_back({stop_, std::move(current_)});
    }
    reap();
}

void LiveInput::start(Scene scene, const RenderOptions& frame) {
    cancel();
    stop_ = std::make_shared<std::atomic<bool>>(false);
    current_ = std::async(std::launch::async, [scene = std::move(scene), options = options_, frame, stop = stop_] {
        CancelScope scope([stop] { return stop->load(); });
        auto r = std::make_unique<FrameRenderer>(scene, options);
        r->prepare(frame);
        return r;
    });
}

std::unique_ptr<FrameRenderer> LiveInput::take() {
    reap();
    if (!current_.valid() || !ready(current_)) return nullptr;
    return current_.get();  // a worker's pv::Error comes out here, and the start is over
}

void LiveInput::reap() {
    for (std::size_t i = 0; i < superseded_.size();) {
        if (!ready(superseded_[i].result)) {
            ++i;
            continue;
        }
        try {
            superseded_[i].result.get();  // its renderer, or its Cancelled, goes unseen
        } catch (const std::exception&) {
        }
        superseded_.erase(superseded_.begin() + std::ptrdiff_t(i));
    }
}

}  // namespace pv
