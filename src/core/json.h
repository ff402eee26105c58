// JSON for every file and report pvcast and its benchmarks write or read: nlohmann's ordered_json.
#pragma once
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

namespace pv {

// Keys stay in the order they were set, so a file reads in the order its figures were measured.
using Json = nlohmann::ordered_json;

// v as printf's `format` rounds it ("%.4f": four decimals), so a file carries no digits beyond the figure's
// precision; null where v is NaN or infinite (JSON has neither; a missing ratio reads as null).
inline Json jsonNumber(double v, const char* format) {
    if (!std::isfinite(v)) return nullptr;
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return std::strtod(buf, nullptr);
}

// The compact text of j. Bytes that are not UTF-8 (a path, a driver string) become U+FFFD instead of throwing,
// so a long benchmark never dies on its last line.
inline std::string jsonText(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

}  // namespace pv
