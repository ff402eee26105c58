// What the CLI tests add to process_run.h: pvcast run through a wrapper, raw float files, the one-line-error check.
#pragma once
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "process_run.h"

namespace pvtest {

// Runs `CLI ARGS` (CLI: the binary, or a wrapper such as `timeout 30 pvcast`); exit status -1 when it died of a signal.
inline Run pvcastWith(const Scratch& s, const std::string& cli, const std::string& args) { return runShell(s, cli + " " + args); }

#ifdef PV_CLI_PATH
// pvcast with a 30 s bound: a regression that blocks on a FIFO would hang the suite, `timeout` turns it into a
// failed check instead.
inline Run bounded(const Scratch& s, const std::string& args) {
    return pvcastWith(s, std::string("timeout 30 ") + PV_CLI_PATH, args);
}
#endif

inline void writeFloats(const std::string& path, const std::vector<float>& v) {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(float)));
}

// One line on stderr, naming the problem, non-zero exit (and not a death by signal).
inline void requireCleanFailure(const Run& r, const std::string& mentions) {
    INFO("stderr: " << r.err);
    REQUIRE(r.status > 0);
    REQUIRE(r.err.rfind("pvcast: error: ", 0) == 0);
    REQUIRE(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    REQUIRE(r.err.find(mentions) != std::string::npos);
}

}  // namespace pvtest
