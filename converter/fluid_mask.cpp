// A VolumeReader that passes v through and reads its fluid marks out of a mask array, a few planes at a time.
#include "converter/fluid_mask.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"

namespace pv {

namespace {

class MaskedReader : public VolumeReader {
public:
    MaskedReader(std::unique_ptr<VolumeReader> v, std::unique_ptr<VolumeReader> mask, bool cells, FluidRule rule,
                 const std::string& name)
        : v_(std::move(v)), mask_(std::move(mask)), cells_(cells), rule_(rule) {
        lattice_ = v_->lattice();
        components_ = v_->components();
        path_ = name;
        time_ = v_->time();
        description_ = v_->description() + ", fluid nodes from '" + name + "'";
        const Dims& d = lattice_.dims;
        const Dims& m = mask_->lattice().dims;
        for (int a = 0; a < 3; ++a) {
            const int want = cells ? std::max(1, d[a] - 1) : d[a];
            if (m[a] != want)
                throw Error("mask '" + name + "' has " + std::to_string(m[0]) + "x" + std::to_string(m[1]) + "x" +
                            std::to_string(m[2]) + " " + (cells ? "cells" : "nodes") + " but the field has " +
                            std::to_string(cells ? std::max(1, d[0] - 1) : d[0]) + "x" +
                            std::to_string(cells ? std::max(1, d[1] - 1) : d[1]) + "x" +
                            std::to_string(cells ? std::max(1, d[2] - 1) : d[2]));
        }
        if (mask_->components() != 1)
            throw Error("mask '" + name + "' has " + std::to_string(mask_->components()) + " components per " +
                        (cells ? "cell" : "node") + "; a mask of fluid nodes needs 1");
    }
    void readSlices(int k0, int k1, float* out) override { v_->readSlices(k0, k1, out); }
    bool hasSolids() const override { return true; }
    void readFluid(int k0, int k1, std::uint8_t* out) override;

private:
    bool blanked(float x) const {
        if (std::isnan(x)) return true;
        if (rule_ == FluidRule::NonZero) return x == 0.f;
        const int bits = int(x);
        return rule_ == FluidRule::GhostPoint ? (bits & 2) != 0 : (bits & 32) != 0;
    }

    std::unique_ptr<VolumeReader> v_, mask_;
    bool cells_;
    FluidRule rule_;
    std::vector<float> values_;
};

void MaskedReader::readFluid(int k0, int k1, std::uint8_t* out) {
    checkSliceRange(k0, k1);
    const Dims& d = lattice_.dims;
    const std::size_t plane = std::size_t(d[0]) * std::size_t(d[1]);
    if (v_->hasSolids()) v_->readFluid(k0, k1, out);
    else std::fill_n(out, plane * std::size_t(k1 - k0), std::uint8_t(1));
    if (!cells_) {
        values_.resize(plane * std::size_t(k1 - k0));
        mask_->readSlices(k0, k1, values_.data());
        for (std::size_t q = 0; q < values_.size(); ++q)
            if (blanked(values_[q])) out[q] = 0;
        return;
    }
    // Node plane k touches cell planes k - 1 and k (those that exist).
    const Dims& c = mask_->lattice().dims;
    const int c0 = std::max(0, k0 - 1), c1 = std::min(c[2], k1);
    const std::size_t cplane = std::size_t(c[0]) * std::size_t(c[1]);
    values_.resize(cplane * std::size_t(std::max(0, c1 - c0)));
    if (c1 > c0) mask_->readSlices(c0, c1, values_.data());
    for (int cz = c0; cz < c1; ++cz)
        for (int cy = 0; cy < c[1]; ++cy)
            for (int cx = 0; cx < c[0]; ++cx) {
                if (!blanked(values_[std::size_t(cz - c0) * cplane + std::size_t(cy) * c[0] + std::size_t(cx)])) continue;
                // A lattice one node thick along an axis has one cell there, at both its nodes' sides.
                for (int n = 0; n < 8; ++n) {
                    const int i = std::min(cx + (n & 1), d[0] - 1), j = std::min(cy + ((n >> 1) & 1), d[1] - 1),
                              k = std::min(cz + ((n >> 2) & 1), d[2] - 1);
                    if (k < k0 || k >= k1) continue;
                    out[std::size_t(k - k0) * plane + std::size_t(j) * d[0] + std::size_t(i)] = 0;
                }
            }
}

}  // namespace

std::unique_ptr<VolumeReader> withFluidMask(std::unique_ptr<VolumeReader> v, std::unique_ptr<VolumeReader> mask,
                                            bool cells, FluidRule rule, const std::string& name) {
    return std::make_unique<MaskedReader>(std::move(v), std::move(mask), cells, rule, name);
}

std::unique_ptr<VolumeReader> withMaskFile(std::unique_ptr<VolumeReader> v, const std::string& maskPath,
                                           const ReaderOptions& opts) {
    ReaderOptions mo = opts;
    mo.maskArray.clear();
    mo.array.clear();
    mo.grid.clear();
    mo.components = 1;
    mo.dims = v->lattice().dims;
    mo.origin = v->lattice().origin;
    mo.spacing = v->lattice().spacing;
    mo.haveDims = true;
    auto mask = openVolume(maskPath, mo);
    if (!mask->lattice().sameAs(v->lattice()) && mask->lattice().dims != v->lattice().dims)
        throw Error("mask '" + maskPath + "' is not on the lattice of the field");
    return withFluidMask(std::move(v), std::move(mask), false, FluidRule::NonZero, maskPath);
}

}  // namespace pv
