// A rendered frame: RGBA8 pixels plus the per-pixel line class and hit depth that parity tests compare.
#pragma once
#include <cstdint>
#include <vector>

namespace pv {

// The float -> 8-bit rounding every backend uses (clamp to [0, 1], round half up), so images compare byte for
// byte. NaN maps to 0 instead of an undefined conversion.
inline std::uint8_t pixelByte(float c) {
    if (!(c > 0.f)) return 0;
    if (c > 1.f) c = 1.f;
    return std::uint8_t(c * 255.f + 0.5f);
}

struct Image {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;  // row 0 is the top
    std::vector<std::uint8_t> cls;   // pvk PV_CLASS_* per pixel
    std::vector<float> depth;        // ray parameter of the visible tube, -1 where none

    Image() = default;
    Image(int w, int h) : width(w), height(h), rgba(std::size_t(w) * h * 4), cls(std::size_t(w) * h), depth(std::size_t(w) * h) {}

    // Stores pixel i from a kernel result (rgba in [0, 1]), the one conversion both backends share.
    template <class Vec4>
    void set(std::size_t i, const Vec4& c, int lineClass, float hitDepth) {
        rgba[i * 4 + 0] = pixelByte(c.x);
        rgba[i * 4 + 1] = pixelByte(c.y);
        rgba[i * 4 + 2] = pixelByte(c.z);
        rgba[i * 4 + 3] = 255;
        cls[i] = std::uint8_t(lineClass);
        depth[i] = hitDepth;
    }
};

// Ray-casting work counters summed over a frame.
struct RenderStats {
    std::uint64_t samples = 0, seeds = 0, hits = 0;
    double seconds = 0;
};

}  // namespace pv
