// Serves v, w, scalars and mask bits to the kernel from a container's NanoVDB topology and its bricks.
#include "core/sparse_source.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/progress.h"

namespace pv {

SparseSource::SparseSource(const PvbFile& file, bool progress) : file_(file), mask_(&file.mask()) {
    firstLeaf_ = mask_->tree().getFirstLeaf();
    bricks_.resize(file.leafCount());
    Progress bar("decode", bricks_.size(), progress);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, bricks_.size()), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) file_.readBrick(i, bricks_[i]);
        bar.add(r.size());
    });
}

const Brick* SparseSource::brickFor(pvk::ivec3 c, int& li, int& lj, int& lk) const {
    // The root's probe walks the tree without an accessor cache, so it is safe from every thread.
    const auto* leaf = mask_->tree().root().probeLeaf(nanovdb::Coord(c.x, c.y, c.z));
    if (!leaf) return nullptr;
    nanovdb::Coord o = leaf->origin();
    li = c.x - o[0];
    lj = c.y - o[1];
    lk = c.z - o[2];
    return &bricks_[std::size_t(leaf - firstLeaf_)];
}

pvk::pv_cell SparseSource::cell(pvk::ivec3 c) const {
    pvk::pv_cell r;
    int i, j, k;
    const Brick* b = brickFor(c, i, j, k);
    r.ok = b ? 1 : 0;
    if (!b) return r;
    for (int n = 0; n < 8; ++n) {
        int q = Brick::node(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1));
        r.v[n] = pvk::vec3(b->channel(0)[q], b->channel(1)[q], b->channel(2)[q]);
        r.w[n] = pvk::vec3(b->channel(3)[q], b->channel(4)[q], b->channel(5)[q]);
    }
    return r;
}

int SparseSource::mask(pvk::ivec3 c) const {
    const auto* leaf = mask_->tree().root().probeLeaf(nanovdb::Coord(c.x, c.y, c.z));
    return leaf && leaf->isActive(nanovdb::Coord(c.x, c.y, c.z)) ? 1 : 0;
}

pvk::pv_scalar_cell SparseSource::scalars(pvk::ivec3 c) const {
    pvk::pv_scalar_cell r;
    int i, j, k;
    const Brick* b = brickFor(c, i, j, k);
    for (int n = 0; n < 8; ++n)
        r.s[n] = b ? b->channel(6)[Brick::node(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1))] : 0.f;
    return r;
}

pvk::pv_grid SparseSource::grid() const { return toKernelGrid(file_.info().lattice); }

}  // namespace pv
