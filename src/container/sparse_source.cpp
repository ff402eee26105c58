// Serves v, w, scalars and mask bits to the kernel from a container's NanoVDB topology and its bricks.
#include "container/sparse_source.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/fields.h"
#include "core/mask.h"
#include "core/progress.h"

namespace pv {

pnanovdb_buf_t maskBuffer(const PvbFile& file) {
    // PNanoVDB reads the grid as 32-bit words; the handle's host buffer is suitably aligned.
    return pnanovdb_make_buf(const_cast<std::uint32_t*>(reinterpret_cast<const std::uint32_t*>(&file.mask())),
                             file.header().maskSize / 4);
}

pvk::pv_cell cellFromBrick(const float* b, pvk::ivec3 c) {
    pvk::pv_cell r;
    r.ok = 1;
    int i = c.x & 7, j = c.y & 7, k = c.z & 7;
    for (int n = 0; n < 8; ++n) {
        int q = Brick::node(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1));
        r.v[n] = pvk::vec3(b[PV_BRICK_CHANNEL(PV_CHANNEL_V) + q], b[PV_BRICK_CHANNEL(PV_CHANNEL_V + 1) + q],
                           b[PV_BRICK_CHANNEL(PV_CHANNEL_V + 2) + q]);
        r.w[n] = pvk::vec3(b[PV_BRICK_CHANNEL(PV_CHANNEL_W) + q], b[PV_BRICK_CHANNEL(PV_CHANNEL_W + 1) + q],
                           b[PV_BRICK_CHANNEL(PV_CHANNEL_W + 2) + q]);
    }
    return r;
}

pvk::pv_scalar_cell scalarsFromBrick(const float* b, pvk::ivec3 c) {
    pvk::pv_scalar_cell r;
    int i = c.x & 7, j = c.y & 7, k = c.z & 7;
    for (int n = 0; n < 8; ++n)
        r.s[n] = b ? b[PV_BRICK_CHANNEL(PV_CHANNEL_CONTEXT) + Brick::node(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1))] : 0.f;
    return r;
}

SparseSource::SparseSource(const PvbFile& file, bool progress) : file_(file) {
    buf_ = maskBuffer(file);
    bricks_.resize(file.leafCount());
    Progress bar("decode", bricks_.size(), progress);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, bricks_.size()), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) file_.readBrick(i, bricks_[i]);
        bar.add(r.size());
    });
}

const Brick* SparseSource::brickFor(pvk::ivec3 c, int& active) const {
    int leaf = -1;
    pvk::pv_topo_lookup(buf_, c, leaf, active);
    return leaf >= 0 ? &bricks_[std::size_t(leaf)] : nullptr;
}

int SparseSource::probe(const pvk::ivec3& c, int& on, int& node) const {
    int leaf;
    return pvk::pv_topo_find(buf_, c, leaf, node, on);
}

int SparseSource::nodeBit(int node, const pvk::ivec3& c) const { return pvk::pv_topo_leaf_bit(buf_, node, c); }

pvk::pv_cell SparseSource::cell(const pvk::ivec3& c) const {
    int active;
    const Brick* b = brickFor(c, active);
    if (!b) {
        pvk::pv_cell r;
        r.ok = 0;
        return r;
    }
    return cellFromBrick(b->data.data(), c);
}

int SparseSource::mask(const pvk::ivec3& c) const {
    int active = 0;
    brickFor(c, active);
    return active;
}

pvk::pv_scalar_cell SparseSource::scalars(const pvk::ivec3& c) const {
    int active;
    const Brick* b = brickFor(c, active);
    return scalarsFromBrick(b ? b->data.data() : nullptr, c);
}

pvk::pv_grid SparseSource::grid() const { return toKernelGrid(file_.info().lattice); }

}  // namespace pv

namespace pv {

FieldSet containerFields(const PvbInfo& info, const Lattice& L) {
    FieldSet fs;
    fs.v = Grid(L, 3);
    fs.w = Grid(L, 3);
    fs.context = Grid(L, 1);
    fs.fScale = info.fScale;
    fs.vScale = info.vScale;
    fs.contextMax = info.contextMax;
    fs.vUnit = info.vUnit;
    fs.wUnit = info.wUnit;
    fs.contextHigh = info.contextHigh;
    fs.contextFill = info.contextFill;
    return fs;
}

void copyBrickNode(const Brick& b, int q, FieldSet& fs, int i, int j, int k) {
    for (int c = 0; c < 3; ++c) {
        fs.v.at(i, j, k)[c] = b.channel(PV_CHANNEL_V + c)[q];
        fs.w.at(i, j, k)[c] = b.channel(PV_CHANNEL_W + c)[q];
    }
    fs.context.at(i, j, k)[0] = b.channel(PV_CHANNEL_CONTEXT)[q];
}

FieldSet denseFields(const SparseSource& src) {
    const PvbInfo& info = src.file().info();
    const Lattice& L = info.lattice;
    checkDims(L.dims, 8);
    FieldSet fs = containerFields(info, L);
    const auto& grid = src.file().mask();
    const auto* leaves = grid.tree().getFirstLeaf();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, src.file().leafCount()), [&](const tbb::blocked_range<std::size_t>& r) {
        Brick b;
        for (std::size_t n = r.begin(); n != r.end(); ++n) {
            src.file().readBrick(n, b);
            nanovdb::Coord o = leaves[n].origin();
            for (int k = 0; k < kBrickDim; ++k)
                for (int j = 0; j < kBrickDim; ++j)
                    for (int i = 0; i < kBrickDim; ++i) {
                        int x = o[0] + i, y = o[1] + j, z = o[2] + k;
                        if (x >= L.dims[0] || y >= L.dims[1] || z >= L.dims[2]) continue;
                        // Neighbouring bricks share their border nodes with identical values, so racing writes agree.
                        copyBrickNode(b, Brick::node(i, j, k), fs, x, y, z);
                    }
        }
    });
    return fs;
}

void restrictToActive(FaceFlags& faces, const SparseSource& src) {
    const Dims& n = faces.dims;
    auto active = [&](int i, int j, int k) {
        if (i < 0 || j < 0 || k < 0 || i >= n[0] - 1 || j >= n[1] - 1 || k >= n[2] - 1) return false;
        return src.mask(pvk::ivec3(i, j, k)) != 0;
    };
    for (int a = 0; a < 3; ++a) {
        int hx = a == 0 ? n[0] : n[0] - 1, hy = a == 1 ? n[1] : n[1] - 1, hz = a == 2 ? n[2] : n[2] - 1;
        tbb::parallel_for(tbb::blocked_range<int>(0, hz), [&](const tbb::blocked_range<int>& r) {
            for (int k = r.begin(); k != r.end(); ++k)
                for (int j = 0; j < hy; ++j)
                    for (int i = 0; i < hx; ++i) {
                        std::uint8_t& f = faces.flags[a][faces.faceIndex(a, i, j, k)];
                        if (!f) continue;
                        int d[3] = {0, 0, 0};
                        d[a] = 1;
                        if (!active(i, j, k) && !active(i - d[0], j - d[1], k - d[2])) f = 0;
                    }
        });
    }
}

}  // namespace pv
