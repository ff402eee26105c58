// The kernel's data access over a .pvb container: NanoVDB topology lookups and decoded bricks.
#pragma once
#include <memory>
#include <vector>

#include "core/brick_codec.h"
#include "core/kernel.h"
#include "core/pvb_file.h"

namespace pv {

// Decodes every brick once (in parallel) and serves cells from them: the in-core sparse path.
// Cells whose leaf the container does not hold come back with ok = 0, which the kernel treats as outside.
class SparseSource final : public pvk::FieldSource {
public:
    explicit SparseSource(const PvbFile& file, bool progress = false);

    pvk::pv_cell cell(pvk::ivec3 c) const override;
    int mask(pvk::ivec3 c) const override;
    pvk::pv_scalar_cell scalars(pvk::ivec3 c) const override;
    int probe(pvk::ivec3 c, int& on) const override;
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

// Clears every face flag whose two cells are both inactive in the container's mask: the faces the
// converter's mask already ruled out, and the ones whose data the container does not hold.
void restrictToActive(FaceFlags& faces, const SparseSource& src);

}  // namespace pv
