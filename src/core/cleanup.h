// Temporary files that must not outlive the process: removed by their owner, and on fatal signals too.
//
// A killed conversion must not leave "out.pvb.tmp-PID-..." behind. The registry is a fixed table that a signal
// handler can walk without locks or allocation: on SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE or SIGXFSZ it unlinks
// every registered path, restores the default action and re-raises the signal, so the process still dies of it
// (exit status, core dump) exactly as it would have. The handlers are installed when a path is registered, and only
// over signals whose disposition is the default: a program's own handler or an ignored signal (nohup) stays.
#pragma once
#include <string>

namespace pv {

// Registers `path` for removal on those signals; returns the slot to pass to unregisterTempPath. Throws pv::Error
// when the path is too long or every slot is taken (both mean a bug: pvcast holds a handful of temporaries).
int registerTempPath(const std::string& path);
// Stops watching the slot (the file was renamed into place or removed). Safe with -1.
void unregisterTempPath(int slot);

// Owns a temporary path: removes the file when it goes out of scope and when a fatal signal arrives first.
// For a file some other code creates at that path, e.g. the container a render converts its input into:
//     TempPathGuard tmp(tempDir / ("pvcast-render-" + pid + ".pvb"));
//     convertToPvb(..., tmp.path(), ...);   // nothing is left behind, whether it returns, throws or is killed
class TempPathGuard {
public:
    explicit TempPathGuard(std::string path);
    ~TempPathGuard();
    TempPathGuard(const TempPathGuard&) = delete;
    TempPathGuard& operator=(const TempPathGuard&) = delete;

    const std::string& path() const { return path_; }
    // Keeps the file: it is no longer removed, neither on scope exit nor on a signal.
    void release();

private:
    std::string path_;
    int slot_ = -1;
};

}  // namespace pv
