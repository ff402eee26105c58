// Tests of the converter's streaming pieces: the bit-packed dilated mask against dilateBox, row Jacobians of
// clipped boxes against analytic derivatives.
#include <catch2/catch.hpp>

#include <nanovdb/util/GridHandle.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <random>

#include "converter/mask_stream.h"
#include "core/cell_bits.h"
#include "core/jacobian_rows.h"
#include "core/mask.h"
#include "converter/topology.h"

namespace {

// Streams a byte mask plane by plane through MaskStream; returns the topology's active cells as bytes.
std::vector<std::uint8_t> streamed(const std::vector<std::uint8_t>& raw, const pv::Dims& c, const pv::Dims& d,
                                   std::uint64_t& count, std::vector<std::uint8_t>& leafOn) {
    pv::Lattice L;
    L.dims = {c[0] + 1, c[1] + 1, c[2] + 1};
    pv::TopologyBuilder topo(L);
    const pv::Dims leaves{(c[0] + 7) / 8, (c[1] + 7) / 8, (c[2] + 7) / 8};
    leafOn.assign(std::size_t(leaves[0]) * leaves[1] * leaves[2], 0);
    {
        pv::MaskStream ms(c, d, topo, leafOn);
        for (int k = 0; k < c[2]; ++k) {
            pv::BitPlane p(c[0], c[1]);
            for (int j = 0; j < c[1]; ++j) pv::packBits(&raw[(std::size_t(k) * c[1] + j) * c[0]], c[0], p.row(j));
            ms.push(std::move(p), pv::BitPlane(c[0], c[1]));
        }
        count = ms.activeCells();
    }
    std::vector<std::uint8_t> buf = topo.finish();
    nanovdb::HostBuffer hb = nanovdb::HostBuffer::create(buf.size());
    std::memcpy(hb.data(), buf.data(), buf.size());
    nanovdb::GridHandle<nanovdb::HostBuffer> h(std::move(hb));
    auto acc = h.grid<nanovdb::ValueMask>()->getAccessor();
    std::vector<std::uint8_t> out(raw.size(), 0);
    for (int k = 0; k < c[2]; ++k)
        for (int j = 0; j < c[1]; ++j)
            for (int i = 0; i < c[0]; ++i) out[(std::size_t(k) * c[1] + j) * c[0] + i] = acc.isActive(nanovdb::Coord(i, j, k));
    return out;
}

}  // namespace

TEST_CASE("the streamed bit mask equals dilateBox on the byte mask", "[mask]") {
    std::mt19937 rng(7);
    const pv::Dims c{70, 13, 29};
    for (pv::Dims d : {pv::Dims{0, 0, 0}, pv::Dims{1, 1, 1}, pv::Dims{3, 0, 2}, pv::Dims{65, 2, 10}}) {
        INFO("dilation " << d[0] << " " << d[1] << " " << d[2]);
        std::vector<std::uint8_t> raw(static_cast<std::size_t>(c[0]) * c[1] * c[2]);
        for (auto& x : raw) x = rng() % 97 == 0;
        std::vector<std::uint8_t> expect = raw;
        pv::dilateBox(expect, c, d);
        std::uint64_t count = 0;
        std::vector<std::uint8_t> leafOn;
        std::vector<std::uint8_t> got = streamed(raw, c, d, count, leafOn);
        CHECK(got == expect);
        std::uint64_t want = 0;
        std::vector<std::uint8_t> wantLeaves(leafOn.size(), 0);
        for (int k = 0; k < c[2]; ++k)
            for (int j = 0; j < c[1]; ++j)
                for (int i = 0; i < c[0]; ++i)
                    if (expect[(std::size_t(k) * c[1] + j) * c[0] + i]) {
                        ++want;
                        wantLeaves[(std::size_t(k / 8) * ((c[1] + 7) / 8) + j / 8) * ((c[0] + 7) / 8) + i / 8] = 1;
                    }
        CHECK(count == want);
        CHECK(leafOn == wantLeaves);
    }
}

namespace {

// A quartic field: fourth-order differences, central and one-sided, differentiate it exactly (up to rounding), so
// its analytic Jacobian is a reference that shares no code with the stencils.
pv::Vec3d quartic(const pv::Vec3d& x) {
    return {x[0] * x[0] * x[0] * x[0] - 2 * x[0] * x[1] + x[2] * x[2] * x[2],
            x[1] * x[1] * x[1] * x[1] + x[0] * x[0] * x[2] - 3 * x[2],
            x[2] * x[2] * x[2] * x[2] + x[0] * x[1] * x[1] * x[1] + 0.5 * x[0]};
}
// dv_c/dx_a at x, row-major as jacobianRow writes it: M[3c + a].
std::array<double, 9> quarticJacobian(const pv::Vec3d& x) {
    return {4 * x[0] * x[0] * x[0] - 2 * x[1], -2 * x[0], 3 * x[2] * x[2],
            2 * x[0] * x[2], 4 * x[1] * x[1] * x[1], x[0] * x[0] - 3,
            x[1] * x[1] * x[1] + 0.5, 3 * x[0] * x[1] * x[1], 4 * x[2] * x[2] * x[2]};
}

}  // namespace

TEST_CASE("row Jacobians of a clipped box are the analytic ones of a quartic, borders included", "[fields]") {
    // Anisotropic spacing, so an axis that took another axis' spacing shows.
    const pv::Lattice L{{23, 9, 14}, {-1.1, -0.8, -1.0}, {0.1, 0.2, 0.15}};
    pv::Grid v(L, 3);
    for (int k = 0; k < L.dims[2]; ++k)
        for (int j = 0; j < L.dims[1]; ++j)
            for (int i = 0; i < L.dims[0]; ++i) {
                const pv::Vec3d f = quartic(L.world(i, j, k));
                for (int c = 0; c < 3; ++c) v.at(i, j, k)[c] = float(f[c]);
            }
    const pv::Dims& n = L.dims;
    // Boxes just large enough for the stencils of their core, at the low end, inside and at the high end: every
    // stencil form (first, second, central, next-to-last, last) on every axis.
    std::size_t nodes = 0;
    double worst = 0, scale = 0;
    for (pv::Dims core : {pv::Dims{0, 0, 0}, pv::Dims{9, 3, 6}, pv::Dims{21, 7, 12}}) {
        int lo[3], hi[3], c1[3];
        for (int a = 0; a < 3; ++a) {
            c1[a] = std::min(n[a], core[a] + 2);
            pv::stencilReach(core[a], c1[a], n[a], lo[a], hi[a]);
        }
        pv::Grid box(pv::Lattice{{hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}, {0, 0, 0}, {1, 1, 1}}, 3);
        for (int k = lo[2]; k < hi[2]; ++k)
            for (int j = lo[1]; j < hi[1]; ++j)
                for (int i = lo[0]; i < hi[0]; ++i)
                    std::memcpy(box.at(i - lo[0], j - lo[1], k - lo[2]), v.at(i, j, k), 3 * sizeof(float));
        pv::FieldBox fb{box.data.data(), {lo[0], lo[1], lo[2]}, box.dims(), n};
        std::vector<float> M(std::size_t(9) * (c1[0] - core[0]));
        for (int k = core[2]; k < c1[2]; ++k)
            for (int j = core[1]; j < c1[1]; ++j) {
                pv::jacobianRow(fb, L.spacing, j, k, core[0], c1[0], M.data());
                for (int i = core[0]; i < c1[0]; ++i) {
                    const std::array<double, 9> want = quarticJacobian(L.world(i, j, k));
                    for (int e = 0; e < 9; ++e) {
                        worst = std::max(worst, std::abs(double(M[9 * std::size_t(i - core[0]) + e]) - want[e]));
                        scale = std::max(scale, std::abs(want[e]));
                    }
                    ++nodes;
                }
            }
    }
    INFO("largest error " << worst << " against derivatives up to " << scale);
    CHECK(nodes == 8 + 8 + 8);
    // Float samples of values up to ~2, differenced over 0.1: rounding alone stays near 1e-6.
    CHECK(worst <= 1e-5 * scale);
}
