// Locale-independent text helpers shared by the header parsers: trimming, splitting, strict number parsing.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/grid.h"

namespace pv::text {

std::string lower(std::string s);
std::string trim(const std::string& s);
// Whitespace-separated words (spaces, tabs, carriage returns, newlines).
std::vector<std::string> words(const std::string& s);

// The whole string must be the number (after trimming); nullopt otherwise.
std::optional<double> parseDouble(std::string s);
std::optional<long long> parseInt(std::string s);

// Shortest round-trip text for a double, never in the locale's format.
std::string numberText(double v);
std::string dimsText(const Dims& d);
// "truncated" when have < need, "too long" otherwise: the one-word verdict in size-mismatch messages.
std::string sizeVerdict(std::uint64_t have, std::uint64_t need);
// "'a', 'b', 'c'", or "none" for an empty list.
std::string quotedList(const std::vector<std::string>& names);

}  // namespace pv::text
