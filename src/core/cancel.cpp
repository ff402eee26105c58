// The thread's innermost cancellation scope and its rate-limited poll.
#include "core/cancel.h"

#include <tbb/task.h>
#include <tbb/task_group.h>

#include <chrono>

namespace pv {

namespace {
thread_local CancelScope* current = nullptr;
constexpr long long kPollNanoseconds = 20'000'000;
}  // namespace

CancelScope::CancelScope(std::function<bool()> poll) : poll_(std::move(poll)), outer_(current) { current = this; }

CancelScope::~CancelScope() { current = outer_; }

void checkCancelled() {
    CancelScope* s = current;
    if (!s) {
        // A worker of a parallel loop: when the calling thread's throw has cancelled the loop, its share of the work
        // ends at the next check too, instead of the loop waiting for every chunk already begun (seconds at 320^3).
        tbb::task_group_context* ctx = tbb::task::current_context();
        if (ctx && ctx->is_group_execution_cancelled()) throw Cancelled();
        return;
    }
    if (!s->cancelled_) {
        const long long now =
            std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
        if (now - s->lastPoll_ < kPollNanoseconds) return;
        s->lastPoll_ = now;
        s->cancelled_ = s->poll_ && s->poll_();
    }
    if (s->cancelled_) throw Cancelled();
}

}  // namespace pv
