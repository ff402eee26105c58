// The one clock pvcast times its work with, and the seconds since a time point on it.
#pragma once
#include <chrono>

namespace pv {

using Clock = std::chrono::steady_clock;

inline double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace pv
