// Run derivation for pass 2: a (for w = b) on the run's stencil reach, then w, vorticity and swirl row by row.
#include "converter/brick_run.h"

#include <algorithm>

namespace pv {

void RunDeriver::derive(const FieldBox& v, const FieldBox* user, WChoice::Kind kind, const Vec3d& spacing,
                        const BrickRun& run, int z0) {
    const Dims& n = v.whole;
    lj_ = run.lj;
    lo_[0] = run.li0 * kLeafDim;
    lo_[1] = run.lj * kLeafDim;
    lo_[2] = z0;
    hi_[0] = std::min(n[0], run.li1 * kLeafDim + 1);
    hi_[1] = std::min(n[1], lo_[1] + kBrickDim);
    hi_[2] = std::min(n[2], z0 + kBrickDim);
    FieldBox second;
    if (kind == WChoice::File || kind == WChoice::Material) second = *user;
    if (kind == WChoice::Jerk) {
        // a on the run's box plus what b's stencils read around it.
        Dims alo, asz;
        for (int a = 0; a < 3; ++a) {
            int ahi;
            stencilReach(lo_[a], hi_[a], n[a], alo[a], ahi);
            asz[a] = ahi - alo[a];
        }
        a_.resize(std::size_t(asz[0]) * asz[1] * asz[2] * 3);
        second = FieldBox{a_.data(), alo, asz, n};
        float* out = a_.data();
        for (int k = alo[2]; k < alo[2] + asz[2]; ++k)
            for (int j = alo[1]; j < alo[1] + asz[1]; ++j, out += 3 * asz[0])
                deriveRow(v, nullptr, WChoice::Acceleration, spacing, j, k, alo[0], alo[0] + asz[0], out, nullptr, nullptr);
    }
    const std::size_t nodes = local(lo_[0], lo_[1], hi_[2]);
    w_.resize(3 * nodes);
    context_.resize(nodes);
    swirl_.resize(nodes);
    for (int k = lo_[2]; k < hi_[2]; ++k)
        for (int j = lo_[1]; j < hi_[1]; ++j) {
            std::size_t q = local(lo_[0], j, k);
            deriveRow(v, &second, kind, spacing, j, k, lo_[0], hi_[0], &w_[3 * q], &context_[q], &swirl_[q]);
        }
}

void RunDeriver::fill(const FieldBox& v, int li, Brick& b) const {
    const Dims& n = v.whole;
    for (int k = 0; k < kBrickDim; ++k)
        for (int j = 0; j < kBrickDim; ++j)
            for (int i = 0; i < kBrickDim; ++i) {
                int gi = li * kLeafDim + i, gj = lj_ * kLeafDim + j, gk = lo_[2] + k;
                int q = Brick::node(i, j, k);
                if (gi >= n[0] || gj >= n[1] || gk >= n[2]) {
                    for (int c = 0; c < kBrickChannels; ++c) b.channel(c)[q] = 0.f;
                    continue;
                }
                const float* p = v.at(gi, gj, gk);
                std::size_t m = local(gi, gj, gk);
                for (int c = 0; c < 3; ++c) {
                    b.channel(PV_CHANNEL_V + c)[q] = p[c];
                    b.channel(PV_CHANNEL_W + c)[q] = w_[3 * m + std::size_t(c)];
                }
                b.channel(PV_CHANNEL_CONTEXT)[q] = context_[m];
                b.channel(PV_CHANNEL_SWIRL)[q] = swirl_[m];
            }
}

}  // namespace pv
