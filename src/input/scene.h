// Opens what a front end names as a render scene: a container as is, anything else as fields (CPU backend) or as
// a temporary container (Vulkan backend), both made only when the renderer asks.
#pragma once
#include "converter/convert.h"
#include "input/input.h"
#include "render/frame_renderer.h"

namespace pv {

class PvbSeries;

// Whether the input names a .pvb container (and not a data set).
bool isContainerInput(const InputOptions& in);

// Whether the input is converted already (a container or a series index): its fields were made when it was.
bool convertedInput(const InputOptions& in);

// The scene of `now`, an input opened as `was` whose live parameters (params.h liveInput: --observer,
// --observer-radius) the viewer changed; refuses, in one line, a converted input, whose fields cannot change.
Scene reopenScene(const InputOptions& was, const InputOptions& now, bool timeSeries);

// The scene of a series container: its times, and step k's container opened when a frame shows it.
Scene seriesScene(std::shared_ptr<const PvbSeries> series);

// Opens the input now, so bad input fails with its own line before any backend starts; loads nothing large.
// `progress`: show the conversion's progress on a terminal.
Scene openScene(const InputOptions& in, bool timeSeries, bool progress);

// The scene of fields from any readers (arrays in memory): `open` gives v's reader, named `name` in messages; w as
// the converter takes it, `openW` giving the second field for w = file. Loads nothing until the renderer asks.
// nanAsSolid: NaN and Inf mark nodes that are no fluid (--nan-as-solid) instead of refusing the input.
Scene readerScene(ReaderFactory open, const std::string& name, const WChoice& w, ReaderFactory openW, bool progress,
                  bool nanAsSolid = false);

}  // namespace pv
