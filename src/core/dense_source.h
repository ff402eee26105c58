// The kernel's data access over dense in-memory grids: v, w, the context scalar and the PV mask.
#pragma once
#include "core/fields.h"
#include "core/kernel.h"
#include "core/mask.h"

namespace pv {

class DenseSource final : public pvk::FieldSource {
public:
    // `mask` may be null: then every cell counts as active.
    DenseSource(const FieldSet& fs, const PvMask* mask);

    pvk::pv_cell cell(const pvk::ivec3& c) const override {
        pvk::pv_cell r;
        for (int n = 0; n < 8; ++n) {
            const float* v = fs_.v.at(c.x + (n & 1), c.y + ((n >> 1) & 1), c.z + ((n >> 2) & 1));
            const float* w = fs_.w.at(c.x + (n & 1), c.y + ((n >> 1) & 1), c.z + ((n >> 2) & 1));
            r.v[n] = pvk::vec3(v[0], v[1], v[2]);
            r.w[n] = pvk::vec3(w[0], w[1], w[2]);
        }
        r.ok = 1;
        return r;
    }
    int mask(const pvk::ivec3& c) const override { return mask_ ? int(mask_->at(c.x, c.y, c.z)) : 1; }
    pvk::pv_scalar_cell scalars(const pvk::ivec3& c) const override {
        pvk::pv_scalar_cell r;
        for (int n = 0; n < 8; ++n) r.s[n] = fs_.context.at(c.x + (n & 1), c.y + ((n >> 1) & 1), c.z + ((n >> 2) & 1))[0];
        return r;
    }

    // Dense grids have no tree: 8^3 blocks without an active cell stand in for empty leaves.
    int probe(const pvk::ivec3& c, int& on, int& node) const override {
        on = mask(c);
        node = 0;
        if (!mask_) return 1;
        return blocks_[(std::size_t(c.z >> 3) * blockDims_[1] + (c.y >> 3)) * blockDims_[0] + (c.x >> 3)] ? 1 : 8;
    }
    pvk::pv_grid grid() const { return toKernelGrid(fs_.v.lattice); }

private:
    const FieldSet& fs_;
    const PvMask* mask_;
    Dims blockDims_{0, 0, 0};
    std::vector<std::uint8_t> blocks_;
};

}  // namespace pv
