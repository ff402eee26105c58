// Lattice comparison and the sanity checks every reader applies before allocating.
#include "core/grid.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "core/cancel.h"
#include "core/error.h"
#include "core/files.h"

namespace pv {

namespace {
std::string gib(double bytes) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g GiB", bytes / double(1 << 30));
    return buf;
}
}  // namespace

bool Lattice::sameAs(const Lattice& o) const {
    if (dims != o.dims) return false;
    for (int a = 0; a < 3; ++a) {
        double tol = 1e-6 * std::max(std::abs(spacing[a]), 1e-30);
        if (std::abs(origin[a] - o.origin[a]) > tol || std::abs(spacing[a] - o.spacing[a]) > tol) return false;
    }
    return true;
}

void checkDims(const Dims& dims, int components, std::size_t maxBytes) {
    for (int a = 0; a < 3; ++a)
        if (dims[a] < 2)
            throw Error("dims must be at least 2 in every axis, got " + std::to_string(dims[0]) + " " +
                        std::to_string(dims[1]) + " " + std::to_string(dims[2]));
    const double bytes = double(dims[0]) * dims[1] * dims[2] * components * sizeof(float);
    const bool machine = maxBytes == 0;
    if (machine) maxBytes = availableMemoryBytes();
    if (bytes > double(maxBytes))
        throw Error("dims " + std::to_string(dims[0]) + " " + std::to_string(dims[1]) + " " + std::to_string(dims[2]) +
                    " would need " + gib(bytes) + " in memory, more than the " + gib(double(maxBytes)) +
                    (machine ? " this machine has available" : " allowed") + "; refusing");
}

std::size_t countNonFinite(const Grid& g) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < g.data.size(); ++i) {
        if ((i & 0xFFFFF) == 0) checkCancelled();  // a whole-grid pass: seconds at 1024^3
        n += !std::isfinite(g.data[i]);
    }
    return n;
}

}  // namespace pv
