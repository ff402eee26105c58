// `pvcast info`: describes an input field or a .pvb container, for people or (with --json) for scripts.
#pragma once
#include "cli/command_line.h"

namespace pv {

int runInfo(const Command& c);

}  // namespace pv
