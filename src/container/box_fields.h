// A container's data on a box of its lattice, and its lines extracted slab by slab: no dense copy of the whole grid.
#pragma once
#include "container/pvb_file.h"
#include "core/extract.h"
#include "core/field_part.h"
#include "core/mask.h"

namespace pv {

// v, w and the context scalar on `box`, from the leaves that overlap it only (zeros where the container holds no
// leaf, as denseFields), with the container's scales (containerFields).
FieldSet boxFields(const PvbFile& file, const NodeBox& box);

// Clears the flags of faces whose two cells are both inactive in the container's mask (restrictToActive, for the
// face flags of a field set over nodes [offset, offset + faces.dims) of the container's lattice).
void restrictToActive(FaceFlags& faces, const PvbFile& file, const Dims& offset);

// The container's lines in cells [z0, z1) along z (all of it: 0 and dims[2] - 1), extracted in z-slabs of
// `slabCells` cells, each from boxFields with ExtractPart's margin, so one slab's leaves are decoded at a time, and
// joined across the slabs (joinPieces). The lines equal those of the whole dense grid (denseFields, restrictToActive,
// extractLines) up to the order and direction of lines and where a loop starts; lines leaving [z0, z1) end on its
// bounding faces. Counters count the faces and points of [z0, z1) once.
ExtractResult extractContainer(const PvbFile& file, const ExtractOptions& options, int z0, int z1, int slabCells = 32);

}  // namespace pv
