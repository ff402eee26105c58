// libFuzzer target for viewer scripts (`pvcast view --script`): parsed as the viewer reads them before its window
// opens. Any pv::Error is a clean refusal; a crash, a sanitizer report, another exception, a step whose number is
// not finite, or a motion beyond the parser's bounds is a finding.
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
            // Motions are bounded by the parser; a time is any finite number (the series refuses one outside its
            // range when the step runs: core/time_axis.h nearest).
            if (!std::isfinite(s.a) || !std::isfinite(s.b)) std::abort();
            if (s.kind != pv::ScriptStep::Time && (std::abs(s.a) > 1e6 || std::abs(s.b) > 1e6)) std::abort();
            if (s.frames < 1 || s.frames > 100000 || s.line < 1) std::abort();
            if (s.writes() && s.args.size() != 1) std::abort();
        }
    } catch (const pv::Error&) {
    }
    return 0;
}
