// Block occupancy for the dense source, so HDDA-style skipping works on in-memory grids too.
#include "core/dense_source.h"

namespace pv {

DenseSource::DenseSource(const FieldSet& fs, const PvMask* mask) : fs_(fs), mask_(mask) {
    if (!mask_) return;
    for (int a = 0; a < 3; ++a) blockDims_[a] = (mask_->cells[a] + 7) / 8;
    blocks_.assign(std::size_t(blockDims_[0]) * blockDims_[1] * blockDims_[2], 0);
    for (int k = 0; k < mask_->cells[2]; ++k)
        for (int j = 0; j < mask_->cells[1]; ++j)
            for (int i = 0; i < mask_->cells[0]; ++i)
                if (mask_->at(i, j, k)) blocks_[(std::size_t(k >> 3) * blockDims_[1] + (j >> 3)) * blockDims_[0] + (i >> 3)] = 1;
}

}  // namespace pv
