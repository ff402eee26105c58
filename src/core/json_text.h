// A JSON string literal for free text (names, paths, drivers): the one quoting used by the CLI and the benches.
#pragma once
#include <cstdio>
#include <string>

namespace pv {

// `s` between double quotes, with quotes, backslashes and control characters escaped.
inline std::string jsonQuote(const std::string& s) {
    std::string r = "\"";
    for (char ch : s) {
        const unsigned char u = static_cast<unsigned char>(ch);
        if (ch == '"' || ch == '\\') {
            r += '\\';
            r += ch;
        } else if (ch == '\n') {
            r += "\\n";
        } else if (u < 0x20) {
            char esc[8];
            std::snprintf(esc, sizeof esc, "\\u%04x", u);
            r += esc;
        } else {
            r += ch;
        }
    }
    return r + "\"";
}

}  // namespace pv
