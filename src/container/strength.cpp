// resolveMinStrength and strengthNote: the one reading of --min-strength for extraction and rendering alike.
#include "container/strength.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/fields.h"

namespace pv {

double resolveMinStrength(double asked, double recorded) {
    return asked >= 0 ? asked : recorded >= 0 ? recorded : kDefaultMinStrength;
}

std::string strengthNote(double asked, double recorded) {
    if (!(asked >= 0 && asked < recorded)) return "";
    char buf[160];
    std::snprintf(buf, sizeof buf, "--min-strength %g is below the container's %g; its mask holds no weaker lines", asked,
                  recorded);
    return buf;
}

void checkMinStrength(double minStrength) {
    if (!std::isfinite(minStrength)) throw Error("--min-strength must be a number >= 0 (0 keeps every line)");
}

}  // namespace pv
