// Prints "label  NN%" in place on a terminal; silent otherwise.
#include "core/progress.h"

#include <unistd.h>

#include <cstdio>

namespace pv {

Progress::Progress(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)), total_(total ? total : 1), enabled_(enabled) {}

Progress::~Progress() {
    if (enabled_ && shown_.load() >= 0) std::fprintf(stderr, "\r%s 100%%\n", label_.c_str());
}

void Progress::add(std::size_t n) {
    if (!enabled_) return;
    std::size_t d = done_.fetch_add(n) + n;
    int pct = int(100.0 * double(d) / double(total_));
    int prev = shown_.load();
    // Print only when the percentage moves, and let one thread do it.
    if (pct > prev && shown_.compare_exchange_strong(prev, pct)) {
        std::lock_guard<std::mutex> lock(print_);
        std::fprintf(stderr, "\r%s %3d%%", label_.c_str(), pct);
        std::fflush(stderr);
    }
}

bool Progress::wanted(bool quiet) { return !quiet && isatty(STDERR_FILENO); }

}  // namespace pv
