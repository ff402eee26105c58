// dv/dt of one step of a 3D time series, read slice by slice from its neighbouring steps' readers.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "converter/convert.h"
#include "core/time_axis.h"

namespace pv {

// The weighted sum of the stencil's steps, read a few slices at a time (each step's reader stays open, so memory is
// the caller's slab windows plus one slab of scratch). `open(k)` opens step k; every step must share step k's
// lattice and hold 3 components.
std::unique_ptr<VolumeReader> openTimeDerivative(const TimeStencil& stencil,
                                                 const std::function<std::unique_ptr<VolumeReader>(std::size_t)>& open,
                                                 const std::string& name);

}  // namespace pv
