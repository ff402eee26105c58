// The CPU backend: runs the shared kernel's ray loop for every pixel, in parallel tiles with TBB.
#pragma once
#include "core/kernel.h"
#include "render/image.h"
#include "render/pixel_subset.h"

namespace pv {

// Renders one frame, or the pixels of `subset` as an image of the subset's grid, from any field source; the source
// decides where v, w and the mask come from.
Image renderCpu(const pvk::FieldSource& src, const pvk::pv_grid& grid, const pvk::pv_render_params& p,
                RenderStats* stats = nullptr, bool progress = false, const PixelSubset& subset = {});

}  // namespace pv
