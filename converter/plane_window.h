// Whole xy planes [z0, z1) of a 3-component field, contiguous and slid forward in z: the converter's slab buffer.
#pragma once
#include <algorithm>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "core/jacobian_rows.h"

namespace pv {

class PlaneWindow {
public:
    // Storage for `capacity` planes, allocated once and never zeroed: every plane is written before it is read.
    PlaneWindow(const Dims& whole, int capacity)
        : whole_(whole), plane_(std::size_t(whole[0]) * std::size_t(whole[1]) * 3), capacity_(capacity),
          data_(new float[plane_ * std::size_t(capacity)]) {}

    // Moves to planes [z0, z1), keeping the ones the old range shares with the new; returns the first plane that
    // the caller must fill (every plane from there to z1).
    int slide(int z0, int z1) {
        if (z1 - z0 > capacity_) throw std::logic_error("plane window too small");
        int keep0 = std::max(z0, z0_), keep1 = std::min(z1, z1_);
        int from = z0;
        if (keep0 == z0 && keep1 > keep0) {
            std::memmove(data_.get(), plane(keep0), std::size_t(keep1 - keep0) * plane_ * sizeof(float));
            from = keep1;
        }
        z0_ = z0;
        z1_ = z1;
        return from;
    }
    float* plane(int k) { return data_.get() + std::size_t(k - z0_) * plane_; }
    const float* plane(int k) const { return data_.get() + std::size_t(k - z0_) * plane_; }
    float* at(int i, int j, int k) { return plane(k) + (std::size_t(j) * std::size_t(whole_[0]) + std::size_t(i)) * 3; }
    std::size_t planeFloats() const { return plane_; }
    int z0() const { return z0_; }
    int z1() const { return z1_; }
    FieldBox box() const { return {data_.get(), {0, 0, z0_}, {whole_[0], whole_[1], z1_ - z0_}, whole_}; }

private:
    Dims whole_;
    std::size_t plane_;
    int capacity_;
    std::unique_ptr<float[]> data_;
    int z0_ = 0, z1_ = 0;
};

}  // namespace pv
