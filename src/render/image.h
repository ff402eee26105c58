// A rendered frame: RGBA8 pixels plus the per-pixel line class and hit depth that parity tests compare.
#pragma once
#include <cstdint>
#include <vector>

namespace pv {

struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;  // row 0 is the top
    std::vector<std::uint8_t> cls;   // pvk PV_CLASS_* per pixel
    std::vector<float> depth;        // ray parameter of the visible tube, -1 where none
};

// The float -> 8-bit rounding every backend uses (clamp to [0, 1], round half up), so images compare byte for
// byte. NaN maps to 0 instead of an undefined conversion.
inline std::uint8_t pixelByte(float c) {
    if (!(c > 0.f)) return 0;
    if (c > 1.f) c = 1.f;
    return std::uint8_t(c * 255.f + 0.5f);
}

// Ray-casting work counters summed over a frame.
struct RenderStats {
    std::uint64_t samples = 0, seeds = 0, hits = 0;
    double seconds = 0;
};

}  // namespace pv
