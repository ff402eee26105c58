// The kernel's data access over dense in-memory grids: v, w, the context scalar and the PV mask.
#pragma once
#include "core/fields.h"
#include "core/kernel.h"
#include "core/mask.h"

namespace pv {

class DenseSource final : public pvk::FieldSource {
public:
    // `mask` may be null: then every cell counts as active.
    DenseSource(const FieldSet& fs, const PvMask* mask) : fs_(fs), mask_(mask) {}

    pvk::pv_cell cell(pvk::ivec3 c) const override {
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
    int mask(pvk::ivec3 c) const override { return mask_ ? int(mask_->at(c.x, c.y, c.z)) : 1; }
    pvk::pv_scalar_cell scalars(pvk::ivec3 c) const override {
        pvk::pv_scalar_cell r;
        for (int n = 0; n < 8; ++n) r.s[n] = fs_.context.at(c.x + (n & 1), c.y + ((n >> 1) & 1), c.z + ((n >> 2) & 1))[0];
        return r;
    }

    pvk::pv_grid grid() const {
        const Lattice& L = fs_.v.lattice;
        pvk::pv_grid g;
        g.origin = pvk::vec3(float(L.origin[0]), float(L.origin[1]), float(L.origin[2]));
        g.spacing = pvk::vec3(float(L.spacing[0]), float(L.spacing[1]), float(L.spacing[2]));
        g.inv_spacing = pvk::vec3(float(1 / L.spacing[0]), float(1 / L.spacing[1]), float(1 / L.spacing[2]));
        g.dims = pvk::ivec3(L.dims[0], L.dims[1], L.dims[2]);
        return g;
    }

private:
    const FieldSet& fs_;
    const PvMask* mask_;
};

}  // namespace pv
