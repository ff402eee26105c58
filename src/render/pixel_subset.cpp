// Subset checks and the scatter of a subset's pixels into the frame they belong to.
#include "render/pixel_subset.h"

#include <cstring>

#include "core/error.h"

namespace pv {

void checkSubset(const PixelSubset& s) {
    if (s.stride < 1 || s.stride > 64 || s.x < 0 || s.y < 0 || s.x >= s.stride || s.y >= s.stride)
        throw Error("a pixel subset needs 1 <= stride <= 64 and offsets in [0, stride), got stride " + std::to_string(s.stride) +
                    " at (" + std::to_string(s.x) + ", " + std::to_string(s.y) + ")");
}

void scatterSubset(const Image& part, const PixelSubset& s, Image& into) {
    if (part.width != s.width(into.width) || part.height != s.height(into.height))
        throw Error("internal: a subset image does not fit its frame");
    for (int j = 0; j < part.height; ++j)
        for (int i = 0; i < part.width; ++i) {
            const std::size_t from = std::size_t(j) * part.width + i;
            const std::size_t to = std::size_t(s.y + j * s.stride) * into.width + std::size_t(s.x + i * s.stride);
            std::memcpy(&into.rgba[to * 4], &part.rgba[from * 4], 4);
            into.cls[to] = part.cls[from];
            into.depth[to] = part.depth[from];
        }
}

}  // namespace pv
