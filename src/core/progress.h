// A thread-safe progress line on stderr, shown only when stderr is a terminal and the user did not ask for quiet.
#pragma once
#include <atomic>
#include <cstddef>
#include <mutex>
#include <string>

namespace pv {

class Progress {
public:
    Progress(std::string label, std::size_t total, bool enabled);
    ~Progress();
    void add(std::size_t n);
    // True when progress lines should appear: stderr is a terminal and quiet is off.
    static bool wanted(bool quiet);

private:
    std::string label_;
    std::size_t total_;
    bool enabled_;
    std::atomic<std::size_t> done_{0};
    std::atomic<int> shown_{-1};
    std::mutex print_;
};

}  // namespace pv
