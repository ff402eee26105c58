// The signal-safe temp-path table: atomics and fixed buffers only, so the handler may read it at any moment.
#include "core/cleanup.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstring>
#include <mutex>

#include "core/error.h"

namespace pv {

namespace {

// A slot is Free, being Filled by its registering thread (the handler skips it), or Armed.
enum : int { kFree = 0, kFilling = 1, kArmed = 2 };

struct Slot {
    std::atomic<int> state{kFree};
    char path[PATH_MAX];
};

constexpr int kSlots = 64;
Slot slots[kSlots];

constexpr int kSignals[] = {SIGHUP, SIGINT, SIGQUIT, SIGTERM, SIGPIPE, SIGXFSZ};

static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");

extern "C" void onFatalSignal(int sig) {
    const int saved = errno;
    for (Slot& s : slots)
        if (s.state.load(std::memory_order_acquire) == kArmed) ::unlink(s.path);
    // Die of the same signal: default action, then re-raise. The signal is blocked while this handler runs, so the
    // raised one is delivered (and kills) as soon as the handler returns.
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    ::sigaction(sig, &dfl, nullptr);
    ::raise(sig);
    errno = saved;
}

void installHandlers() {
    for (int sig : kSignals) {
        struct sigaction old {};
        if (::sigaction(sig, nullptr, &old) != 0) continue;
        if ((old.sa_flags & SA_SIGINFO) || old.sa_handler != SIG_DFL) continue;  // someone else's, or ignored
        struct sigaction sa {};
        sa.sa_handler = onFatalSignal;
        sigfillset(&sa.sa_mask);  // no second signal interrupts the cleanup
        sa.sa_flags = SA_RESTART;
        ::sigaction(sig, &sa, nullptr);
    }
}

}  // namespace

int registerTempPath(const std::string& path) {
    {
        // Checked on every registration (a handful per run), not once: a disposition reset to the default since,
        // by a library or a test harness, gets the cleanup again.
        static std::mutex m;
        std::lock_guard<std::mutex> lock(m);
        installHandlers();
    }
    if (path.empty() || path.size() >= PATH_MAX) throw Error("internal: temporary path of " + std::to_string(path.size()) + " bytes");
    for (int i = 0; i < kSlots; ++i) {
        int expected = kFree;
        if (!slots[i].state.compare_exchange_strong(expected, kFilling, std::memory_order_acq_rel)) continue;
        std::memcpy(slots[i].path, path.c_str(), path.size() + 1);
        slots[i].state.store(kArmed, std::memory_order_release);
        return i;
    }
    throw Error("internal: more than " + std::to_string(kSlots) + " temporary files at once");
}

void unregisterTempPath(int slot) {
    if (slot >= 0 && slot < kSlots) slots[slot].state.store(kFree, std::memory_order_release);
}

TempPathGuard::TempPathGuard(std::string path) : path_(std::move(path)), slot_(registerTempPath(path_)) {}

TempPathGuard::~TempPathGuard() {
    if (slot_ < 0) return;
    ::unlink(path_.c_str());
    unregisterTempPath(slot_);
}

void TempPathGuard::release() {
    unregisterTempPath(slot_);
    slot_ = -1;
}

}  // namespace pv
