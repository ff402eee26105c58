// Helpers for the tests that run real Gerris simulations: skipping without Gerris, running it, GTS solids.
#pragma once
#include <catch2/catch.hpp>
#include <cstdlib>
#include <iostream>
#include <string>

#include "test_bytes.h"

namespace pvtest {

inline bool onPath(const std::string& program) {
    return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

// Without Gerris the process exits with 77, which CTest (SKIP_RETURN_CODE 77 on the gerris tests) reports
// as skipped: visible, unlike a silent pass. ./run test installs Gerris, so CI does run these.
inline void requireGerris(const std::string& solver = "gerris2D") {
    if (onPath(solver) && onPath("shapes")) return;
    WARN(solver + " is not installed");
    std::cout << "SKIP: " << solver << " is not installed (apt-get install gerris)" << std::endl;
    std::exit(77);
}

// gerris3D and what it compiles expressions with (libgfs-dev): the sphere's solid, the TGV's initial field.
inline void requireGerris3D() {
    requireGerris("gerris3D");
    if (std::system("pkg-config --exists gerris3D") == 0) return;
    WARN("libgfs-dev is not installed: gerris3D cannot compile expressions");
    std::cout << "SKIP: libgfs-dev is not installed (apt-get install libgfs-dev)" << std::endl;
    std::exit(77);
}

// Runs a shell command in `dir`, its output into dir/log; fails the test with the log when it fails.
inline void runIn(const TempDir& dir, const std::string& command) {
    const int rc = std::system(("cd '" + dir.path.string() + "' && (" + command + ") > run.log 2>&1").c_str());
    INFO(readBytes(dir.file("run.log")));
    REQUIRE(rc == 0);
}

// A cylinder of radius r about (0, y0) as the GTS surface Gerris reads: shapes' ellipse is a closed tube of
// radius 0.25 along z, scaled here (a GTS solid, so Gerris compiles nothing at run time).
inline void writeCylinder(const TempDir& dir, double r, double y0 = 0) {
    runIn(dir, "shapes -n 256 ellipse | awk -v s=" + std::to_string(4 * r) + " -v y0=" + std::to_string(y0) +
                   " 'BEGIN { CONVFMT = OFMT = \"%.10g\" } NR == 1 { nv = $1 } "
                   "NR > 1 && NR <= nv + 1 { $1 *= s; $2 = $2 * s + y0 } { print }' > cylinder.gts");
}

}  // namespace pvtest
