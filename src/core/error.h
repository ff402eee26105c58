// The one exception type that pvcast's library code throws; main() catches it once and prints one line.
#pragma once
#include <stdexcept>
#include <string>

namespace pv {

struct Error : std::runtime_error {
    explicit Error(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace pv
