// The strength criterion a front end asks for, weighed against the one a container's mask was built with.
#pragma once
#include <string>

namespace pv {

// The criterion that applies: `asked` when it is >= 0, else the container's `recorded` one (>= 0; < 0: no
// container), else kDefaultMinStrength. Every front end resolves a criterion left unset this one way.
double resolveMinStrength(double asked, double recorded);

// The note a user gets when `asked` is below the container's `recorded` criterion (its mask holds no weaker
// lines, so they cannot come back); empty otherwise. The CLI, Python and ParaView show the same words.
std::string strengthNote(double asked, double recorded);

// Throws pv::Error unless `minStrength` is finite (negative means "left unset": resolveMinStrength).
void checkMinStrength(double minStrength);

}  // namespace pv
