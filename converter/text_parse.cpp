// Locale-independent text helpers: from_chars/to_chars only, so a German locale never turns "0.5" into 0.
#include "converter/text_parse.h"

#include <cctype>
#include <charconv>

#include "core/printable.h"

namespace pv::text {

namespace {
const char* const kSpace = " \t\r\n\f\v";
}

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string trim(const std::string& s) {
    std::size_t b = s.find_first_not_of(kSpace);
    if (b == std::string::npos) return "";
    return s.substr(b, s.find_last_not_of(kSpace) - b + 1);
}

std::vector<std::string> words(const std::string& s) {
    std::vector<std::string> out;
    std::size_t i = 0;
    while ((i = s.find_first_not_of(kSpace, i)) != std::string::npos) {
        std::size_t e = s.find_first_of(kSpace, i);
        out.push_back(s.substr(i, e - i));
        i = e;
    }
    return out;
}

std::optional<double> parseDouble(std::string s) {
    s = trim(s);
    if (!s.empty() && s[0] == '+') s.erase(0, 1);
    double v = 0;
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
    return v;
}

std::optional<long long> parseInt(std::string s) {
    s = trim(s);
    if (!s.empty() && s[0] == '+') s.erase(0, 1);
    long long v = 0;
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
    return v;
}

std::string numberText(double v) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

std::string dimsText(const Dims& d) {
    return std::to_string(d[0]) + " " + std::to_string(d[1]) + " " + std::to_string(d[2]);
}

std::string sizeVerdict(std::uint64_t have, std::uint64_t need) { return have < need ? "truncated" : "too long"; }

std::string quotedList(const std::vector<std::string>& names) {
    if (names.empty()) return "none";
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "'" : ", '") + shown(n) + "'";  // names come from files
    return out;
}

}  // namespace pv::text
