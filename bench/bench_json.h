// The benchmarks' JSON: ordered_json values with figures rounded to their precision, and the top-level object
// written member by member, so a long run's output shows each result as soon as it is measured.
#pragma once
#include <cstdio>
#include <string>

#include "core/grid.h"
#include "core/json.h"

namespace pvbench {

using pv::Json;

// A figure rounded as printf's `format` would print it; null when not finite.
inline Json num(double v, const char* format = "%.6g") { return pv::jsonNumber(v, format); }
inline Json vec3(const pv::Vec3d& v) { return Json::array({num(v[0]), num(v[1]), num(v[2])}); }
inline Json dims3(const pv::Dims& d) { return Json::array({d[0], d[1], d[2]}); }

// One JSON object on stdout, one member per line; an array member can be streamed element by element. Every
// member and element is flushed as it is written. finish() closes the object; a run that fails before it leaves
// the output unterminated, so no reader takes it for a complete one.
class StreamedObject {
public:
    StreamedObject() = default;
    StreamedObject(const StreamedObject&) = delete;
    StreamedObject& operator=(const StreamedObject&) = delete;

    void member(const std::string& key, const Json& value) {
        open(key);
        put(pv::jsonText(value));
    }
    void beginArray(const std::string& key) {
        open(key);
        put("[");
        elements_ = 0;
    }
    void element(const Json& value) { put(std::string(elements_++ ? ",\n  " : "\n  ") + pv::jsonText(value)); }
    void endArray() { put(elements_ ? "\n]" : "]"); }
    void finish() { put(members_ ? "}\n" : "{}\n"); }

private:
    void open(const std::string& key) { put(std::string(members_++ ? ",\n " : "{") + pv::jsonText(Json(key)) + ": "); }
    static void put(const std::string& s) {
        std::fputs(s.c_str(), stdout);
        std::fflush(stdout);
    }
    int members_ = 0, elements_ = 0;
};

}  // namespace pvbench
