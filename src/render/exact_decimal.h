// The shortest decimal spelling of a double that reads back as the same double: cameras in files and printed
// command lines keep every bit, yet 30 stays "30" and 1.5 stays "1.5", as ParaView writes them.
#pragma once
#include <charconv>
#include <string>

namespace pv {

inline std::string exactDecimal(double x) {
    char buf[64];
    const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, x);
    return std::string(buf, r.ptr);
}

}  // namespace pv
