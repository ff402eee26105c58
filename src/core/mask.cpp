// Computes the Bernstein face flags and the dilated per-cell PV mask, in parallel over z-slabs with TBB.
#include "core/mask.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/cell_components.h"
#include "core/cancel.h"
#include "core/error.h"
#include "core/face_inner_row.h"
#include "core/thread_scratch.h"

namespace pv {

namespace {

// The two in-face axes of a face with normal `axis`, in (u, v) order.
inline void faceAxes(int axis, int& ua, int& va) {
    ua = axis == 0 ? 1 : 0;
    va = axis == 2 ? 1 : 2;
}

inline pvk::vec3 load(const Grid& g, int i, int j, int k) {
    const float* p = g.at(i, j, k);
    return pvk::vec3(p[0], p[1], p[2]);
}

}  // namespace

void faceCorners(const FieldSet& fs, int axis, int i, int j, int k, pvk::vec3 v[4], pvk::vec3 w[4]) {
    int ua, va;
    faceAxes(axis, ua, va);
    for (int c = 0; c < 4; ++c) {
        int n[3] = {i, j, k};
        n[ua] += c & 1;
        n[va] += c >> 1;
        v[c] = load(fs.v, n[0], n[1], n[2]);
        w[c] = load(fs.w, n[0], n[1], n[2]);
    }
}

Vec3d facePoint(const Lattice& L, int axis, int i, int j, int k, double u, double v) {
    int ua, va;
    faceAxes(axis, ua, va);
    double n[3] = {double(i), double(j), double(k)};
    n[ua] += u;
    n[va] += v;
    return L.world(n[0], n[1], n[2]);
}

std::size_t FaceFlags::faceIndex(int axis, int i, int j, int k) const {
    // Along the normal there are dims[axis] node planes; along the other axes dims - 1 cells.
    int nx = axis == 0 ? dims[0] : dims[0] - 1;
    int ny = axis == 1 ? dims[1] : dims[1] - 1;
    return (std::size_t(k) * ny + j) * nx + i;
}

void signCodeRow(const float* v, const float* w, int count, std::uint8_t* out) {
    for (int q = 0; q < count; ++q, v += 3, w += 3)
        out[q] = std::isfinite(v[0]) && std::isfinite(w[0])
                     ? std::uint8_t(pvk::pv_sign_code(pvk::vec3(v[0], v[1], v[2]), pvk::vec3(w[0], w[1], w[2])))
                     : kNoFluidCode;
}

void faceRow(const FieldBox& v, const FieldBox& w, const CodeBox& codes, int axis, int i0, int j, int k, int count,
             std::uint8_t* out) {
    int ua, va;
    faceAxes(axis, ua, va);
    // A face's corners are its base node plus the node strides of its two in-face axes.
    const std::ptrdiff_t cs[3] = {1, std::ptrdiff_t(codes.size[0]), std::ptrdiff_t(codes.size[0]) * codes.size[1]};
    const std::ptrdiff_t vs[3] = {3, std::ptrdiff_t(3) * v.size[0], std::ptrdiff_t(3) * v.size[0] * v.size[1]};
    const std::ptrdiff_t ws[3] = {3, std::ptrdiff_t(3) * w.size[0], std::ptrdiff_t(3) * w.size[0] * w.size[1]};
    const std::uint8_t* C = codes.at(i0, j, k);
    const std::ptrdiff_t c1 = cs[ua], c2 = cs[va], c3 = cs[ua] + cs[va];
    // The corner codes' AND for the whole row first: a plain byte loop, and most faces are decided by it or by
    // one component's hull test.
    // Plain pointers: a byte store may alias a thread_local vector's own pointer, which kept these loops scalar.
    thread_local std::vector<std::uint8_t> codeBuf, culledBuf;
    thread_local std::vector<float> innerBuf;
    codeBuf.resize(std::size_t(count));
    culledBuf.resize(std::size_t(count));
    innerBuf.resize(5 * std::size_t(count));
    std::uint8_t* __restrict faceCode = codeBuf.data();
    std::uint8_t* __restrict culled = culledBuf.data();
    // A corner that is no fluid culls the face (no normal code has kNoFluidCode's bit, so none ANDs to it).
    for (int q = 0; q < count; ++q) {
        const std::uint8_t a = C[q], b = C[q + c1], c = C[q + c2], d = C[q + c3];
        faceCode[q] = ((a | b | c | d) & kNoFluidCode) ? kNoFluidCode : std::uint8_t(a & b & c & d);
        culled[q] = 0;
    }
    const std::ptrdiff_t voff[4] = {0, vs[ua], vs[va], vs[ua] + vs[va]};
    const std::ptrdiff_t woff[4] = {0, ws[ua], ws[va], ws[ua] + ws[va]};
    const float* V = v.at(i0, j, k);
    const float* W = w.at(i0, j, k);
    // pvk::pv_face_may_vanish_coded face by face, reordered: component k's hull test for the whole row at once
    // (faceInnerRow, in SIMD lanes), for k = 0, 1, 2 while some face still needs it. A face is culled when some
    // component one-signed at its corners is one-signed at its inner points too, in whatever order they are tried.
    float* const points[5] = {innerBuf.data(), innerBuf.data() + count, innerBuf.data() + 2 * std::size_t(count),
                              innerBuf.data() + 3 * std::size_t(count), innerBuf.data() + 4 * std::size_t(count)};
    const float *__restrict p1 = points[0], *__restrict p3 = points[1], *__restrict p4 = points[2],
                            *__restrict p5 = points[3], *__restrict p7 = points[4];
    // The thread's previous row tried first the component that culled most there: neighbouring rows are alike,
    // so most rows then need one pass (the order changes no verdict).
    thread_local int first = 0;
    int best = -1, bestCount = 0;
    for (int t = 0; t < 3; ++t) {
        const int comp = (first + t) % 3;
        const int bits = 9 << comp;  // no bit of kNoFluidCode
        int need = 0;
        for (int q = 0; q < count; ++q) need |= (faceCode[q] & bits) & (culled[q] - 1);
        if (!need) continue;
        faceInnerRow(V, W, voff, woff, comp, count, points);
        int n = 0;
        for (int q = 0; q < count; ++q) {
            const int code = faceCode[q];
            if (culled[q] || !(code & bits)) continue;
            const float sign = (code & (1 << comp)) != 0 ? 1.0f : -1.0f;
            culled[q] = pvk::pv_face_inner_points_signed(p1[q], p3[q], p4[q], p5[q], p7[q], sign);
            n += culled[q];
        }
        if (n > bestCount) best = comp, bestCount = n;
    }
    if (best >= 0) first = best;
    for (int q = 0; q < count; ++q) {
        const int code = faceCode[q];
        out[q] = code == kNoFluidCode ? 0 : (code == 0 ? 1 : std::uint8_t(!culled[q]));
    }
}

namespace {

// What one mask keeps between its stages: the face flags (when the caller gave none), the nodes' sign codes and
// fluid bytes, the cells to exclude. Lent per call (core/thread_scratch.h).
struct MaskScratch {
    FaceFlags faces;
    std::vector<std::uint8_t> codes, fluid, exclude;
    std::size_t bytes() const {
        return faces.flags[0].capacity() + faces.flags[1].capacity() + faces.flags[2].capacity() + codes.capacity() +
               fluid.capacity() + exclude.capacity();
    }
};

// computeFaceFlags into ff, whose arrays are resized, not cleared: every face is written.
void faceFlagsInto(const FieldSet& fs, FaceFlags& ff, std::vector<std::uint8_t>& codeData) {
    ff.dims = fs.v.dims();
    const Dims& n = ff.dims;
    for (int a = 0; a < 3; ++a) {
        std::size_t count = 1;
        for (int b = 0; b < 3; ++b) count *= std::size_t(b == a ? n[b] : n[b] - 1);
        ff.flags[a].resize(count);
    }
    const FieldBox v = FieldBox::of(fs.v), w = FieldBox::of(fs.w);
    codeData.resize(fs.v.lattice.nodeCount());
    tbb::parallel_for(0, n[2], [&](int k) {
        checkCancelled();
        for (int j = 0; j < n[1]; ++j) signCodeRow(v.at(0, j, k), w.at(0, j, k), n[0], &codeData[fs.v.lattice.index(0, j, k)]);
    });
    const CodeBox codes{codeData.data(), {0, 0, 0}, n};
    tbb::parallel_for(tbb::blocked_range<int>(0, n[2]), [&](const tbb::blocked_range<int>& r) {
        for (int k = r.begin(); k != r.end(); ++k)
            for (int a = 0; a < 3; ++a) {
                checkCancelled();
                if (a != 2 && k >= n[2] - 1) continue;
                int hi[2] = {a == 0 ? n[0] : n[0] - 1, a == 1 ? n[1] : n[1] - 1};
                for (int j = 0; j < hi[1]; ++j) faceRow(v, w, codes, a, 0, j, k, hi[0], &ff.flags[a][ff.faceIndex(a, 0, j, k)]);
            }
    });
}

}  // namespace

FaceFlags computeFaceFlags(const FieldSet& fs) {
    FaceFlags ff;
    ScratchLease<MaskScratch> s;
    faceFlagsInto(fs, ff, s->codes);
    return ff;
}

Dims maskDilation(double radius, const Lattice& L) {
    double diagonal = 0;
    for (int a = 0; a < 3; ++a) diagonal += std::pow((L.dims[a] - 1) * L.spacing[a], 2);
    diagonal = std::sqrt(diagonal);
    auto text = [](double x) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", x);
        return std::string(buf);
    };
    if (!(radius > 0 && std::isfinite(radius)))
        throw Error("--radius must be a positive number of world units, got " + text(radius));
    if (radius > diagonal)
        throw Error("--radius " + text(radius) + " is larger than the whole domain (its diagonal is " + text(diagonal) +
                    "); the tube radius is in world units, by default one voxel (" +
                    text(std::max({L.spacing[0], L.spacing[1], L.spacing[2]})) + ")");
    Dims d;
    for (int a = 0; a < 3; ++a)
        d[a] = int(std::min(std::ceil(radius / L.spacing[a] - 1e-9), double(std::max(L.dims[a] - 1, 0))));
    return d;
}

bool cellStrong(const FieldBox& v, int i, int j, int k, const pvk::vec3& invSpacing, float minRate) {
    if (!(minRate > 0)) return true;
    pvk::pv_cell c;
    for (int n = 0; n < 8; ++n) {
        const float* p = v.at(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1));
        c.v[n] = pvk::vec3(p[0], p[1], p[2]);
        c.w[n] = pvk::vec3(0.f);
    }
    c.ok = 1;
    return pvk::pv_cell_strong(c, invSpacing, minRate);
}

void clearWeakCells(BitPlane& cells, const FieldBox& v, int k, const Lattice& L, float minRate) {
    if (!(minRate > 0)) return;
    const pvk::vec3 inv = toKernelGrid(L).inv_spacing;  // the kernel's own, so the verdicts agree bit for bit
    tbb::parallel_for(0, cells.ny, [&](int j) {
        std::uint64_t* row = cells.row(j);
        for (int w = 0; w < cells.words; ++w)
            for (std::uint64_t bits = row[w]; bits != 0; bits &= bits - 1) {
                const int b = __builtin_ctzll(bits);
                if (!cellStrong(v, 64 * w + b, j, k, inv, minRate)) row[w] &= ~(std::uint64_t(1) << b);
            }
    });
}

bool cellFluid(const FieldBox& v, const FieldBox& w, int i, int j, int k) {
    for (int n = 0; n < 8; ++n) {
        const int a = i + (n & 1), b = j + ((n >> 1) & 1), c = k + ((n >> 2) & 1);
        if (!std::isfinite(v.at(a, b, c)[0]) || !std::isfinite(w.at(a, b, c)[0])) return false;
    }
    return true;
}

namespace {

// The cells lines are drawn in (1: a candidate of a kept group) and the cells the mask must never hold (1: no
// fluid, or a candidate of a dropped group), per cell x fastest; counts into m.
void lineCells(const FieldSet& fs, const FaceFlags& ff, float minRate, PvMask& m, std::vector<std::uint8_t>& raw,
               MaskScratch& scratch, const std::function<bool(int, int, int)>& active = {}) {
    std::vector<std::uint8_t>& exclude = scratch.exclude;
    const Dims& n = ff.dims;
    m.cells = {n[0] - 1, n[1] - 1, n[2] - 1};
    const Dims& c = m.cells;
    std::size_t total = std::size_t(c[0]) * c[1] * c[2];
    // Per cell: 1 a candidate, 2 also strong (hysteresis), 4 no fluid.
    raw.assign(total, 0);
    const FieldBox v = FieldBox::of(fs.v), w = FieldBox::of(fs.w);
    const pvk::vec3 inv = toKernelGrid(fs.v.lattice).inv_spacing;
    // Per node: 1 where v and w are finite (cellFluid's test), so a cell's fluidity is an AND of its corners' bytes.
    std::vector<std::uint8_t>& fluid = scratch.fluid;
    fluid.resize(fs.v.lattice.nodeCount());
    tbb::parallel_for(0, n[2], [&](int k) {
        for (int j = 0; j < n[1]; ++j) {
            const float *pv = v.at(0, j, k), *pw = w.at(0, j, k);
            std::uint8_t* o = &fluid[fs.v.lattice.index(0, j, k)];
            for (int i = 0; i < n[0]; ++i) o[i] = std::isfinite(pv[3 * i]) && std::isfinite(pw[3 * i]);
        }
    });
    const std::size_t nrow = std::size_t(n[0]), nplane = nrow * std::size_t(n[1]);
    tbb::parallel_for(tbb::blocked_range<int>(0, c[2]), [&](const tbb::blocked_range<int>& r) {
        checkCancelled();
        for (int k = r.begin(); k != r.end(); ++k)
            for (int j = 0; j < c[1]; ++j) {
                // The six faces of the cells of row (j, k) as rows of the face arrays, and the corner rows.
                const std::uint8_t* x0 = &ff.flags[0][ff.faceIndex(0, 0, j, k)];
                const std::uint8_t* y0 = &ff.flags[1][ff.faceIndex(1, 0, j, k)];
                const std::uint8_t* y1 = &ff.flags[1][ff.faceIndex(1, 0, j + 1, k)];
                const std::uint8_t* z0 = &ff.flags[2][ff.faceIndex(2, 0, j, k)];
                const std::uint8_t* z1 = &ff.flags[2][ff.faceIndex(2, 0, j, k + 1)];
                const std::uint8_t* f00 = &fluid[std::size_t(k) * nplane + std::size_t(j) * nrow];
                const std::uint8_t *f10 = f00 + nrow, *f01 = f00 + nplane, *f11 = f01 + nrow;
                std::uint8_t* out = &raw[m.cellIndex(0, j, k)];
                for (int i = 0; i < c[0]; ++i) {
                    const int fl = f00[i] & f00[i + 1] & f10[i] & f10[i + 1] & f01[i] & f01[i + 1] & f11[i] & f11[i + 1];
                    const int any = x0[i] | x0[i + 1] | y0[i] | y1[i] | z0[i] | z1[i];
                    // 4: no fluid; 1: may hold a line (decided below, where the strength is tested).
                    out[i] = std::uint8_t(fl ? (any ? 1 : 0) : 4);
                }
                for (int i = 0; i < c[0]; ++i) {
                    if (out[i] != 1 || !cellStrong(v, i, j, k, inv, minRate)) {
                        out[i] = out[i] == 4 ? 4 : 0;
                        continue;
                    }
                    out[i] = minRate > 0 && cellStrong(v, i, j, k, inv, kStrongFactor * minRate) ? 3 : 1;
                }
            }
    });
    exclude.resize(total);
    for (std::size_t q = 0; q < total; ++q) {
        exclude[q] = raw[q] == 4;
        m.solidCells += raw[q] == 4;
        raw[q] = raw[q] == 4 ? 0 : raw[q];
    }
    if (active) {
        for (int k = 0; k < c[2]; ++k)
            for (int j = 0; j < c[1]; ++j)
                for (int i = 0; i < c[0]; ++i) {
                    std::uint8_t& x = raw[m.cellIndex(i, j, k)];
                    if (x && !active(i, j, k)) x = 0;
                }
    } else if (minRate > 0) {
        // The same groups the converter finds, plane by plane through the same class.
        CellComponents groups(c);
        const std::size_t plane = std::size_t(c[0]) * c[1];
        std::vector<std::uint8_t> bytes(static_cast<std::size_t>(c[0]));
        for (int k = 0; k < c[2]; ++k) {
            checkCancelled();  // one thread walks every plane here
            BitPlane cand(c[0], c[1]), strong(c[0], c[1]), fx(c[0] + 1, c[1]), fy(c[0], c[1] + 1), fz(c[0], c[1]);
            for (int j = 0; j < c[1]; ++j) {
                const std::uint8_t* row = &raw[std::size_t(k) * plane + std::size_t(j) * c[0]];
                for (int i = 0; i < c[0]; ++i) bytes[std::size_t(i)] = row[i] & 1;
                packBits(bytes.data(), c[0], cand.row(j));
                for (int i = 0; i < c[0]; ++i) bytes[std::size_t(i)] = (row[i] >> 1) & 1;
                packBits(bytes.data(), c[0], strong.row(j));
                // The face arrays' rows are the planes' rows (flags are 0 or 1).
                packBits(&ff.flags[0][ff.faceIndex(0, 0, j, k)], c[0] + 1, fx.row(j));
                packBits(&ff.flags[2][ff.faceIndex(2, 0, j, k)], c[0], fz.row(j));
                packBits(&ff.flags[1][ff.faceIndex(1, 0, j, k)], c[0], fy.row(j));
            }
            packBits(&ff.flags[1][ff.faceIndex(1, 0, c[1], k)], c[0], fy.row(c[1]));
            groups.addPlane(cand, strong, fx, fy, fz);
        }
        groups.resolve();
        for (int k = 0; k < c[2]; ++k) {
            checkCancelled();
            BitPlane kept, dropped;
            groups.plane(k, kept, dropped);
            for (int j = 0; j < c[1]; ++j)
                for (int i = 0; i < c[0]; ++i) {
                    const std::size_t q = std::size_t(k) * plane + std::size_t(j) * c[0] + std::size_t(i);
                    raw[q] = kept.get(i, j) ? 1 : 0;
                    exclude[q] |= dropped.get(i, j) ? 1 : 0;
                }
        }
        m.droppedCells = groups.droppedCells();
    }
    for (auto& x : raw) x = x != 0;
}

}  // namespace

void keepStrongFaces(FaceFlags& ff, const FieldSet& fs, float minRate, const std::function<bool(int, int, int)>& active) {
    const Dims& n = ff.dims;
    PvMask m;
    std::vector<std::uint8_t> strong;
    ScratchLease<MaskScratch> scratch;
    lineCells(fs, ff, minRate, m, strong, *scratch, active);
    const Dims& c = m.cells;
    auto cell = [&](int i, int j, int k) { return (std::size_t(k) * c[1] + j) * c[0] + i; };
    for (int a = 0; a < 3; ++a)
        tbb::parallel_for(0, a == 2 ? n[2] : c[2], [&](int k) {
            const int hj = a == 1 ? n[1] : c[1], hi = a == 0 ? n[0] : c[0];
            for (int j = 0; j < hj; ++j)
                for (int i = 0; i < hi; ++i) {
                    std::uint8_t& f = ff.flags[a][ff.faceIndex(a, i, j, k)];
                    if (!f) continue;
                    int lo[3] = {i, j, k};
                    bool any = false;
                    for (int side = -1; side <= 0 && !any; ++side) {
                        int q[3] = {lo[0], lo[1], lo[2]};
                        q[a] += side;
                        if (q[a] >= 0 && q[a] < c[a]) any = strong[cell(q[0], q[1], q[2])] != 0;
                    }
                    if (!any) f = 0;
                }
        });
}

namespace {

PvMask maskFrom(const FieldSet& fs, const FaceFlags& ff, double radius, float minRate, MaskScratch& scratch) {
    PvMask m;
    std::vector<std::uint8_t> raw;
    lineCells(fs, ff, minRate, m, raw, scratch);
    const std::vector<std::uint8_t>& exclude = scratch.exclude;
    const Dims& c = m.cells;
    const std::size_t total = raw.size();
    std::size_t rawCount = 0;
    for (auto x : raw) rawCount += x;
    m.rawFraction = double(rawCount) / double(total);

    if (radius > 0 || !(radius >= 0)) m.dilation = maskDilation(radius, fs.v.lattice);
    dilateBox(raw, c, m.dilation);
    for (std::size_t q = 0; q < total; ++q)
        if (exclude[q]) raw[q] = 0;
    m.active = std::move(raw);
    std::size_t activeCount = 0;
    for (auto x : m.active) activeCount += x;
    m.activeFraction = double(activeCount) / double(total);
    return m;
}

}  // namespace

PvMask computeMask(const FieldSet& fs, double radius, float minRate) {
    ScratchLease<MaskScratch> scratch;
    faceFlagsInto(fs, scratch->faces, scratch->codes);
    return maskFrom(fs, scratch->faces, radius, minRate, *scratch);
}

PvMask computeMask(const FieldSet& fs, const FaceFlags& ff, double radius, float minRate) {
    ScratchLease<MaskScratch> scratch;
    return maskFrom(fs, ff, radius, minRate, *scratch);
}

}  // namespace pv
