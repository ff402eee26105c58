// The v -> c v property check shared by the analytic and the Gerris tests: same lines, same image.
#pragma once
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/dense_source.h"
#include "container/extract_lines.h"
#include "render/cpu_renderer.h"
#include "render/render_options.h"

namespace pvtest {

inline pv::Grid scaled(pv::Grid v, double c) {
    for (float& x : v.data) x = float(double(x) * c);
    return v;
}

inline pv::Image renderOf(const pv::FieldSet& fs, bool dvr) {
    pv::RenderOptions o;
    o.width = 160;
    o.height = 120;
    o.dvr = dvr;
    pvk::pv_render_params p = pv::makeRenderParams(o, fs);
    pv::PvMask mask = pv::computeMask(fs, pv::tubeRadius(o, fs.v.lattice), p.newton.min_rate);
    pv::DenseSource src(fs, &mask);
    return pv::renderCpu(src, src.grid(), p);
}

// The extraction as `pvcast extract` runs it: with the default strength criterion.
inline pv::ExtractResult linesOf(const pv::FieldSet& fs) { return pv::extractFieldLines(fs, {}); }

// Exact scalings (powers of two) leave every float operation exact: the lines must come out bit for bit, with
// swirl (1 / time) scaled by c, and the image byte for byte. Any absolute tolerance left would show here.
inline void checkIdentical(const pv::ExtractResult& a, const pv::ExtractResult& b, const pv::Image& ia, const pv::Image& ib,
                    double c) {
    REQUIRE(b.lines.size() == a.lines.size());
    std::size_t differing = 0;
    for (std::size_t l = 0; l < a.lines.size(); ++l) {
        const pv::PolyLine &pa = a.lines[l], &pb = b.lines[l];
        REQUIRE(pb.points.size() == pa.points.size());
        for (std::size_t i = 0; i < pa.points.size(); ++i)
            differing += pa.points[i] != pb.points[i] || pa.cls[i] != pb.cls[i] || double(pa.swirl[i]) * c != double(pb.swirl[i]) ||
                         pa.residual[i] != pb.residual[i];
    }
    CHECK(differing == 0);
    CHECK(ia.rgba == ib.rgba);
    CHECK(ia.cls == ib.cls);
    CHECK(ia.depth == ib.depth);
}

// Line pixels of another class, and interior line pixels of the same class at a depth more than 0.01 voxel away.
// Interior: all eight neighbours show a line too. At a tube's silhouette the ray grazes the tube, and a line moved
// by d shifts the hit by about sqrt(2 r d): the 0.001 voxel a rounding moves a root becomes 0.02-0.7 voxel of depth
// there (tornado, 160 x 120). The silhouette's coverage is still checked, by the class count.
struct ImageDiff {
    std::size_t cls = 0, depth = 0, lines = 0;
};
inline ImageDiff imageDiff(const pv::Lattice& L, const pv::Image& ia, const pv::Image& ib) {
    ImageDiff d;
    const float voxel = float(std::max({L.spacing[0], L.spacing[1], L.spacing[2]}));
    const long w = long(ia.width), h = long(ia.height);
    auto interior = [&](long x, long y) {
        for (long dy = -1; dy <= 1; ++dy)
            for (long dx = -1; dx <= 1; ++dx) {
                const long u = x + dx, v = y + dy;
                if (u < 0 || v < 0 || u >= w || v >= h || ia.cls[std::size_t(v * w + u)] == 0) return false;
            }
        return true;
    };
    for (std::size_t i = 0; i < ia.cls.size(); ++i) {
        d.lines += ia.cls[i] != 0;
        if (ia.cls[i] != ib.cls[i]) ++d.cls;
        else if (ia.cls[i] != 0 && interior(long(i) % w, long(i) / w) && std::abs(ia.depth[i] - ib.depth[i]) > 0.01f * voxel)
            ++d.depth;
    }
    return d;
}

// At most 1 in 100 line pixels differ, or at most twice as many as `allowed` (what a unit-free perturbation of the
// same size, v -> (1 + 1e-7) v, changes in the image: real data can be that sensitive to one rounding).
inline void checkImagesNearlyIdentical(const pv::Lattice& L, const pv::Image& ia, const pv::Image& ib, ImageDiff allowed) {
    const ImageDiff d = imageDiff(L, ia, ib);
    INFO(d.cls << " pixels of another class, " << d.depth << " at another depth, of " << d.lines << " line pixels; "
               << "v -> (1 + 1e-7) v alone: " << allowed.cls << " and " << allowed.depth);
    CHECK(d.cls <= std::max(d.lines / 100, 2 * allowed.cls));
    CHECK(d.depth <= std::max(d.lines / 100, 2 * allowed.depth));
}

// Decimal scalings round every sample of c v once (a relative change of 6e-8), which can move a root across a face
// edge or a seed across a tolerance like any such perturbation of the data: every face point but 1 in 100 must
// be matched by one of the same class within 0.01 voxel (the roots of lines nearly tangent to a face move most),
// and every line pixel but 1 in 100 (or as many as the rounding itself changes, see below) must show the same
// class at a depth within 0.01 voxel.
inline void checkNearlyIdentical(const pv::Lattice& L, const pv::ExtractResult& a, const pv::ExtractResult& b,
                          const pv::Image& ia, const pv::Image& ib, ImageDiff allowed = {}) {
    // Buckets of a quarter voxel; a point's match may sit in a neighbouring bucket (face points lie on bucket edges).
    auto cellOf = [&](const pv::Vec3d& p, int ax) { return (long long)std::floor((p[ax] - L.origin[ax]) / L.spacing[ax] * 4); };
    auto key = [](long long i, long long j, long long k) { return (i * 4099 + j) * 4099 + k; };
    std::unordered_multimap<long long, std::pair<pv::Vec3d, int>> pointsB;
    std::size_t total = 0;
    for (const auto& l : b.lines)
        for (std::size_t i = 0; i < l.points.size(); ++i)
            pointsB.emplace(key(cellOf(l.points[i], 0), cellOf(l.points[i], 1), cellOf(l.points[i], 2)),
                            std::make_pair(l.points[i], l.cls[i]));
    std::size_t unmatched = 0;
    double worst = 0;
    for (const auto& l : a.lines)
        for (std::size_t i = 0; i < l.points.size(); ++i, ++total) {
            double best = 1e30;
            const long long c0 = cellOf(l.points[i], 0), c1 = cellOf(l.points[i], 1), c2 = cellOf(l.points[i], 2);
            for (int n = 0; n < 27; ++n) {
                auto range = pointsB.equal_range(key(c0 + n % 3 - 1, c1 + n / 3 % 3 - 1, c2 + n / 9 - 1));
                for (auto it = range.first; it != range.second; ++it) {
                    double d = 0;
                    for (int ax = 0; ax < 3; ++ax) d = std::max(d, std::abs(it->second.first[ax] - l.points[i][ax]) / L.spacing[ax]);
                    if (it->second.second == l.cls[i]) best = std::min(best, d);
                }
            }
            if (best < 0.01) worst = std::max(worst, best);
            else ++unmatched;
        }
    std::size_t pointsInB = pointsB.size();
    INFO("unmatched " << unmatched << " of " << total << " points (the others within " << worst << " voxel); "
                       << pointsInB << " points in the scaled lines");
    CHECK(unmatched <= total / 100);
    CHECK(std::abs(double(pointsInB) - double(total)) <= double(total) / 100);
    checkImagesNearlyIdentical(L, ia, ib, allowed);
}

// v scaled by powers of two (bit-identical results) and by decimal factors 1e-30 .. 1e30 (nearly identical): far
// beyond float32's comfortable range, where v x w overflowed (|v| >= 1e15) or vanished (<= 1e-15) before the
// derivation normalised v by its own scale (core/fields.h unitOf).
// measureRounding: bound the decimal scalings' image differences by those of v -> (1 + 1e-7) v as well, a
// perturbation by one rounding with no change of units (for real data; the analytic sets need no such allowance).
inline void checkScaling(const pv::Grid& v, const std::string& w, const std::string& name, bool measureRounding = false) {
    const pv::FieldSet ref = pv::deriveFields(v, pv::WChoice::parse(w));
    const pv::ExtractResult refLines = linesOf(ref);
    const pv::Image refImage = renderOf(ref, true);
    REQUIRE(!refLines.lines.empty());
    REQUIRE(std::count_if(refImage.cls.begin(), refImage.cls.end(), [](std::uint8_t c) { return c != 0; }) > 0);
    ImageDiff rounding;
    if (measureRounding)
        rounding = imageDiff(v.lattice, refImage, renderOf(pv::deriveFields(scaled(v, 1 + 1e-7), pv::WChoice::parse(w)), true));
    // (Not 2^-100: there the data's smallest components fall below float's normal range, so c v itself is rounded.)
    for (double c : {std::ldexp(1.0, -50), std::ldexp(1.0, -10), std::ldexp(1.0, 10), std::ldexp(1.0, 50),
                     std::ldexp(1.0, 100)}) {
        INFO(name << " with w = " << w << ", v scaled by " << c);
        const pv::FieldSet fs = pv::deriveFields(scaled(v, c), pv::WChoice::parse(w));
        checkIdentical(refLines, linesOf(fs), refImage, renderOf(fs, true), c);
    }
    for (double c : {1e-30, std::ldexp(1.0, -100), 1e-15, 1e-6, 1e6, 1e15, 1e30}) {
        INFO(name << " with w = " << w << ", v scaled by " << c);
        const pv::FieldSet fs = pv::deriveFields(scaled(v, c), pv::WChoice::parse(w));
        checkNearlyIdentical(v.lattice, refLines, linesOf(fs), refImage, renderOf(fs, true), rounding);
    }
}

}  // namespace pvtest
