// Fluid marks from a second array on the lattice: --mask-array, VTK's vtkGhostType and vtkValidPointMask.
#pragma once
#include <memory>
#include <string>

#include "converter/volume_reader.h"

namespace pv {

// How a mask value reads: nonzero is fluid (a validity array: --mask-array, vtkValidPointMask), or VTK's ghost
// bits: a point with HIDDENPOINT (2) or a cell with HIDDENCELL (32) is blanked.
enum class FluidRule { NonZero, GhostPoint, GhostCell };

// v's reader with the fluid marks of `mask`, a 1-component array on v's lattice or, with `cells`, on its cells.
// A node is no fluid when its own value says so or, for cell data, when any of the cells around it is blanked (the
// data of a blanked cell cannot be interpolated, so no node of it may be trusted). Marks v itself knows (a
// Gerris solid) stay. Throws pv::Error when the mask's lattice does not fit v's.
std::unique_ptr<VolumeReader> withFluidMask(std::unique_ptr<VolumeReader> v, std::unique_ptr<VolumeReader> mask,
                                            bool cells, FluidRule rule, const std::string& name);

// The same for inputs without named arrays (NRRD, raw, legacy VTK, Gerris): --mask-array names a scalar file on v's
// lattice, which openVolume reads (raw with v's geometry and 1 component).
std::unique_ptr<VolumeReader> withMaskFile(std::unique_ptr<VolumeReader> v, const std::string& maskPath,
                                           const ReaderOptions& opts);

}  // namespace pv
