// Text for messages: untrusted bytes made safe for a terminal (a file's bytes quoted in an error must not drive the
// user's terminal), and numbers printed by one printf format.
#pragma once
#include <cstddef>
#include <string>

namespace pv {

// `s` with every byte that could act on a terminal written as an escape: control characters (ESC, CR, BEL, ...,
// DEL) and C1 controls (U+0080..U+009F, which some terminals obey as CSI and friends) become \xNN, invalid UTF-8
// bytes too; printable ASCII and valid UTF-8 text (file names in any language) pass unchanged. A newline becomes
// \n, so the result is always one line.
std::string printable(const std::string& s);

// File content quoted in a message: printable(), cut to at most `maxChars` input bytes with "..." after the cut.
std::string shown(const std::string& s, std::size_t maxChars = 60);

// `x` printed with the printf format `f` (one double conversion, such as "%g" or "%.3f s").
std::string formatted(const char* f, double x);

}  // namespace pv
