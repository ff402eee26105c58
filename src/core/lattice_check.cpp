// checkSpacing and checkGeometry: one set of words for a lattice pvcast cannot work on, whoever reads it.
#include "core/lattice_check.h"

#include <charconv>
#include <cmath>
#include <string>

#include "core/error.h"

namespace pv {

void checkSpacing(const Lattice& l) {
    for (int a = 0; a < 3; ++a) {
        char s[64];
        *std::to_chars(s, s + sizeof s - 1, l.spacing[a]).ptr = 0;
        if (!(std::isfinite(l.spacing[a]) && l.spacing[a] > 0))
            throw Error("spacing along axis " + std::to_string(a) + " is " + s + "; it must be positive and finite");
        if (!(l.spacing[a] >= kMinSpacing && l.spacing[a] <= kMaxSpacing))
            throw Error("spacing along axis " + std::to_string(a) + " is " + s +
                        "; pvcast computes in float32, so it must lie between 1e-30 and 1e30");
        if (!std::isfinite(l.origin[a])) throw Error("the origin is not finite");
    }
}

void checkGeometry(const Lattice& l) {
    const Dims& d = l.dims;
    for (int a = 0; a < 3; ++a)
        if (d[a] < 2)
            throw Error("dims must be at least 2 in every axis, got " + std::to_string(d[0]) + " " +
                        std::to_string(d[1]) + " " + std::to_string(d[2]));
    checkSpacing(l);
}

}  // namespace pv
