// An interleaved subset of a frame's pixels, what one pass of progressive refinement renders.
#pragma once
#include "core/kernel.h"
#include "render/image.h"

namespace pv {

// The pixels (x + i * stride, y + j * stride) of a frame: the kernel's pv_pixel_subset with the whole frame as
// default. Backends render a subset as an image of its own grid (width() x height()); each of its pixels gets the
// bytes the full frame gives that pixel, since it casts the same ray.
struct PixelSubset {
    int stride = 1, x = 0, y = 0;

    int width(int frameWidth) const { return pvk::pv_subset_extent(frameWidth, x, stride); }
    int height(int frameHeight) const { return pvk::pv_subset_extent(frameHeight, y, stride); }
    bool whole() const { return stride == 1; }
    pvk::pv_pixel_subset kernel() const {
        pvk::pv_pixel_subset s;
        s.stride = stride;
        s.x = x;
        s.y = y;
        return s;
    }
};

// Throws pv::Error unless 1 <= stride <= 64 and 0 <= x, y < stride.
void checkSubset(const PixelSubset& s);

// Copies a subset's image into the frame-sized image `into`, pixel (i, j) to (x + i * stride, y + j * stride).
void scatterSubset(const Image& part, const PixelSubset& s, Image& into);

}  // namespace pv
