// A container's data on a box of its lattice, for extraction slab by slab (extract_lines.h): no dense copy of the whole grid.
#pragma once
#include <functional>

#include "container/pvb_file.h"
#include "core/field_part.h"
#include "core/mask.h"

namespace pv {

// v, w and the context scalar on `box`, from the leaves that overlap it only (zeros where the container holds no
// leaf, as denseFields), with the container's scales (containerFields).
FieldSet boxFields(const PvbFile& file, const NodeBox& box);

// Whether cell (i, j, k) of a box at node `offset` of the container's lattice is active in its mask (false outside).
std::function<bool(int, int, int)> maskActive(const PvbFile& file, const Dims& offset);

// Clears the flags of faces whose two cells are both inactive in the container's mask (restrictToActive, for the
// face flags of a field set over nodes [offset, offset + faces.dims) of the container's lattice).
void restrictToActive(FaceFlags& faces, const PvbFile& file, const Dims& offset);

}  // namespace pv
