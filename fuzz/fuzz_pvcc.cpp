// libFuzzer target for ParaView camera files (.pvcc): read through the input policy from a memfd, as `--camera`
// reads them. Any pv::Error is a clean refusal; a crash, a sanitizer report, another exception or a camera that is
// not finite is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "core/error.h"
#include "fuzz_input.h"
#include "render/camera_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    pvfuzz::MemFile file(data, size);
    try {
        const pv::CameraSpec c = pv::readPvcc(file.path());
        // What the reader accepts must be a camera: finite vectors, a field of view in (0, 180).
        for (double x : *c.position) if (!std::isfinite(x)) std::abort();
        for (double x : *c.target) if (!std::isfinite(x)) std::abort();
        for (double x : c.up) if (!std::isfinite(x)) std::abort();
        if (!(c.fovDeg > 0 && c.fovDeg < 180)) std::abort();
        // and it writes back as a file that reads to the same camera.
        const pv::CameraSpec again = pv::parsePvcc(pv::pvccText(c), "again");
        if (*again.position != *c.position || *again.target != *c.target || again.up != c.up || again.fovDeg != c.fovDeg)
            std::abort();
    } catch (const pv::Error&) {
    }
    return 0;
}
