// The kernel's data access over a .pvb container: NanoVDB topology lookups and decoded bricks.
#pragma once
#include <memory>
#include <vector>

#include "container/brick_codec.h"
#include "core/kernel.h"
#include "container/pvb_file.h"

namespace pv {

// The container's Mask grid as PNanoVDB sees it (32-bit words, grid at offset 0).
pnanovdb_buf_t maskBuffer(const PvbFile& file);

// Cell c's corner values from the decoded brick of its leaf (kBrickFloats floats), as the kernel wants them;
// every source that serves bricks (in-core or paged) shares these, so all read nodes identically.
pvk::pv_cell cellFromBrick(const float* brick, pvk::ivec3 c);
// The context scalar at c's corners; zeros when brick is null (no leaf there).
pvk::pv_scalar_cell scalarsFromBrick(const float* brick, pvk::ivec3 c);

// Decodes every brick once (in parallel) and serves cells from them: the in-core sparse path.
// Cells whose leaf the container does not hold come back with ok = 0, which the kernel treats as outside.
class SparseSource final : public pvk::FieldSource {
public:
    explicit SparseSource(const PvbFile& file, bool progress = false);

    pvk::pv_cell cell(const pvk::ivec3& c) const override;
    int mask(const pvk::ivec3& c) const override;
    pvk::pv_scalar_cell scalars(const pvk::ivec3& c) const override;
    int probe(const pvk::ivec3& c, int& on, int& node) const override;
    int nodeBit(int node, const pvk::ivec3& c) const override;
    pvk::pv_grid grid() const;
    const PvbFile& file() const { return file_; }

    // The brick of the cell's leaf (null when the leaf is absent) and the cell's mask bit.
    const Brick* brickFor(pvk::ivec3 c, int& active) const;

private:
    const PvbFile& file_;
    pnanovdb_buf_t buf_;
    std::vector<Brick> bricks_;
};

}  // namespace pv

namespace pv {

struct FieldSet;
struct FaceFlags;

// The container's data laid out densely again (zeros where it holds no leaf), for the extraction path.
FieldSet denseFields(const SparseSource& src);

// Zero fields over `L` (the container's lattice, or a box of it) for bricks to be copied into, with the scales the
// container recorded: what denseFields and boxFields (container/box_fields.h) start from.
FieldSet containerFields(const PvbInfo& info, const Lattice& L);
// Copies v, w and the context of node `q` of brick `b` into node (i, j, k) of `fs`.
void copyBrickNode(const Brick& b, int q, FieldSet& fs, int i, int j, int k);

// Clears every face flag whose two cells are both inactive in the container's mask: the faces the
// converter's mask already ruled out, and the ones whose data the container does not hold.
void restrictToActive(FaceFlags& faces, const SparseSource& src);

}  // namespace pv
