// Annotations over a finished frame: the domain's outline, a legend and an axes triad, in a small bitmap font.
#pragma once
#include <cstdint>
#include <vector>

#include "core/kernel.h"
#include "render/render_options.h"

namespace pv {

// Whether `o` asks for any annotation (--outline, --legend, --axes).
inline bool wantsAnnotations(const RenderOptions& o) { return o.outline || o.legend || o.axes; }

// Draws what `o` asks for over a frame's pixels (RGBA, row 0 on top, width x height as in p), drawn once on the
// finished image, so every backend and the viewer show the same: the outline of the domain box where no tube lies
// in front of it (depth: the tubes' ray parameters, -1 where none, as Image::depth), the legend (the line classes'
// colours, or the colormap's bar with its range and units, and the context volume's bar when it is on) and the
// axes triad. The text is stb_easy_font's bitmap font, scaled with the image. p is the frame's kernel block.
void annotate(std::vector<std::uint8_t>& rgba, const std::vector<float>& depth, const pvk::pv_render_params& p,
              const RenderOptions& o);

// The part [lo, hi] of colormap `id` whose colours stand out from `background` (at least kLineContrast apart in
// RGB): swirl-coloured lines use only it, so no line is drawn in the background's colour (magma's black on a dark
// background, say). The whole map when no part does.
constexpr float kLineContrast = 0.4f;
void contrastingRange(int id, pvk::vec3 background, float& lo, float& hi);

}  // namespace pv
