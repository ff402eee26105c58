// Cooperative cancellation of long library calls: a front end (the Python module's Ctrl-C) installs a poll on the
// thread that makes the call, and the library checks it between its passes, bands, tiles and slabs.
#pragma once
#include <functional>

#include "core/error.h"

namespace pv {

// What a cancelled call throws; front ends turn it into their own interruption (Python: KeyboardInterrupt).
struct Cancelled : Error {
    Cancelled() : Error("interrupted") {}
};

// Installs `poll` (true: stop) for the calls this thread makes while the scope lives; scopes nest, the innermost
// polls. The poll runs on this thread only, at most every 20 ms, so it may take a lock (Python's GIL) to look.
class CancelScope {
public:
    explicit CancelScope(std::function<bool()> poll);
    ~CancelScope();
    CancelScope(const CancelScope&) = delete;
    CancelScope& operator=(const CancelScope&) = delete;

private:
    friend void checkCancelled();
    std::function<bool()> poll_;
    CancelScope* outer_;
    long long lastPoll_ = 0;  // steady-clock nanoseconds
    bool cancelled_ = false;
};

// Throws Cancelled once the poll of this thread's scope has said stop. The calling thread runs its own share of a
// parallel loop's work and meets the check there; its throw cancels the loop, and the loop's worker threads (which
// have no scope) throw too at their next check, so the loop ends within one slab instead of one chunk per worker.
// Elsewhere, on a thread without a scope, it costs a thread-local read.
void checkCancelled();

}  // namespace pv
