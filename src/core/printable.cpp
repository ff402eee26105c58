// The escaping behind printable(): a small UTF-8 validator that passes text and escapes everything else.
#include "core/printable.h"

#include <cstdio>

namespace pv {

namespace {

void escape(std::string& out, unsigned char c) {
    if (c == '\n') {
        out += "\\n";
        return;
    }
    if (c == '\t') {
        out += "\\t";
        return;
    }
    char buf[5];
    std::snprintf(buf, sizeof buf, "\\x%02x", c);
    out += buf;
}

// Length of the valid UTF-8 sequence at s[i] (2..4), or 0 when it is not one (or encodes a C1 control).
std::size_t utf8Length(const std::string& s, std::size_t i) {
    const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
    const unsigned char c = b(0);
    const std::size_t n = c >= 0xF0 ? (c <= 0xF4 ? 4 : 0) : c >= 0xE0 ? 3 : c >= 0xC2 ? 2 : 0;
    if (n == 0 || i + n > s.size()) return 0;
    for (std::size_t k = 1; k < n; ++k)
        if ((b(k) & 0xC0) != 0x80) return 0;
    unsigned cp = c & (0x7F >> n);
    for (std::size_t k = 1; k < n; ++k) cp = (cp << 6) | (b(k) & 0x3F);
    const unsigned least[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < least[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;  // overlong, too big, surrogate
    if (cp >= 0x80 && cp <= 0x9F) return 0;                                         // C1 controls
    return n;
}

}  // namespace

std::string printable(const std::string& s) {
    std::string out;
    out.reserve(s.size());
    for (std::size_t i = 0; i < s.size();) {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        if (c >= 0x20 && c < 0x7F) {
            out.push_back(char(c));
            ++i;
        } else if (std::size_t n = c >= 0x80 ? utf8Length(s, i) : 0) {
            out.append(s, i, n);
            i += n;
        } else {
            escape(out, c);
            ++i;
        }
    }
    return out;
}

std::string shown(const std::string& s, std::size_t maxChars) {
    if (s.size() <= maxChars) return printable(s);
    std::size_t cut = maxChars;
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;  // not inside a UTF-8 sequence
    return printable(s.substr(0, cut)) + "...";
}

std::string formatted(const char* f, double x) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, x);
    return buf;
}

}  // namespace pv
