// libFuzzer target for viewer scripts (`pvcast view --script`): parsed as the viewer reads them before its window
// opens. Any pv::Error is a clean refusal; a crash, a sanitizer report, another exception, or a step whose motion
// is not a finite number within the parser's bounds is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "viewer/script.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        for (const pv::ScriptStep& s : pv::parseScript(text, "fuzz.txt")) {
            if (!std::isfinite(s.a) || !std::isfinite(s.b) || std::abs(s.a) > 1e6 || std::abs(s.b) > 1e6) std::abort();
            if (s.frames < 1 || s.frames > 100000 || s.line < 1) std::abort();
            if (s.writes() && s.args.size() != 1) std::abort();
        }
    } catch (const pv::Error&) {
    }
    return 0;
}
