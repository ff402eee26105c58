// Track ids by greedy nearest-line matching, with the previous step's segments binned in a hash grid of bound-sized cells.
#include "core/line_tracks.h"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <unordered_map>

#include "core/error.h"

namespace pv {

namespace {

struct Segment {
    Vec3d a, b;
    std::size_t line;
};

double pointSegment(const Vec3d& p, const Segment& s) {
    Vec3d d{s.b[0] - s.a[0], s.b[1] - s.a[1], s.b[2] - s.a[2]}, q{p[0] - s.a[0], p[1] - s.a[1], p[2] - s.a[2]};
    const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    double t = dd > 0 ? (q[0] * d[0] + q[1] * d[1] + q[2] * d[2]) / dd : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    double r = 0;
    for (int a = 0; a < 3; ++a) r += std::pow(q[a] - t * d[a], 2);
    return std::sqrt(r);
}

struct CellKey {
    long long i, j, k;
    bool operator==(const CellKey& o) const { return i == o.i && j == o.j && k == o.k; }
};
struct CellHash {
    std::size_t operator()(const CellKey& c) const {
        return std::size_t(c.i * 73856093LL) ^ std::size_t(c.j * 19349663LL) ^ std::size_t(c.k * 83492791LL);
    }
};

}  // namespace

void assignTracks(const std::vector<PolyLine>& prev, std::vector<PolyLine>& next, const Lattice& L, long long& nextId,
                  double boundCells) {
    if (!(boundCells > 0 && std::isfinite(boundCells))) throw Error("the track distance must be a positive number of cells");
    const double cell = std::max({L.spacing[0], L.spacing[1], L.spacing[2]});
    const double bound = boundCells * cell, cap = 2 * bound;
    // Segments (and lone points) of the previous step, binned by the cell of cap's size holding their midpoint; a
    // query then looks at the 27 bins around a point, which hold every segment within cap whose length is below cap.
    std::vector<Segment> segs;
    for (std::size_t l = 0; l < prev.size(); ++l) {
        const auto& p = prev[l].points;
        if (p.size() == 1) segs.push_back({p[0], p[0], l});
        for (std::size_t i = 0; i + 1 < p.size(); ++i) segs.push_back({p[i], p[i + 1], l});
        if (prev[l].closed && p.size() > 2) segs.push_back({p.back(), p.front(), l});
    }
    auto keyOf = [&](const Vec3d& x) {
        return CellKey{(long long)std::floor(x[0] / cap), (long long)std::floor(x[1] / cap), (long long)std::floor(x[2] / cap)};
    };
    std::unordered_map<CellKey, std::vector<std::size_t>, CellHash> bins;
    std::vector<std::size_t> longSegs;  // segments longer than cap (rare): checked against every point
    for (std::size_t s = 0; s < segs.size(); ++s) {
        const Segment& g = segs[s];
        double len = 0;
        for (int a = 0; a < 3; ++a) len += std::pow(g.b[a] - g.a[a], 2);
        if (std::sqrt(len) >= cap) {
            longSegs.push_back(s);
            continue;
        }
        bins[keyOf({(g.a[0] + g.b[0]) / 2, (g.a[1] + g.b[1]) / 2, (g.a[2] + g.b[2]) / 2})].push_back(s);
    }

    // Candidate pairs (distance, next line, prev line).
    std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
    std::unordered_map<std::size_t, double> nearest;  // per prev line: this point's distance
    std::unordered_map<std::size_t, double> sum;      // per prev line: summed capped distances of A's points so far
    for (std::size_t a = 0; a < next.size(); ++a) {
        const auto& pts = next[a].points;
        if (pts.empty()) continue;
        sum.clear();
        for (std::size_t i = 0; i < pts.size(); ++i) {
            nearest.clear();
            const CellKey c = keyOf(pts[i]);
            auto visit = [&](std::size_t s) {
                const double d = pointSegment(pts[i], segs[s]);
                if (d >= cap) return;
                auto it = nearest.find(segs[s].line);
                if (it == nearest.end()) nearest.emplace(segs[s].line, d);
                else it->second = std::min(it->second, d);
            };
            for (long long dk = -1; dk <= 1; ++dk)
                for (long long dj = -1; dj <= 1; ++dj)
                    for (long long di = -1; di <= 1; ++di) {
                        auto it = bins.find({c.i + di, c.j + dj, c.k + dk});
                        if (it != bins.end())
                            for (std::size_t s : it->second) visit(s);
                    }
            for (std::size_t s : longSegs) visit(s);
            // A prev line first seen at point i was at least cap away from points 0 .. i-1.
            for (const auto& [line, d] : nearest) {
                auto it = sum.find(line);
                if (it == sum.end()) sum.emplace(line, double(i) * cap + d);
                else it->second += d;
            }
            for (auto& [line, total] : sum)
                if (!nearest.count(line)) total += cap;
        }
        for (const auto& [line, total] : sum) {
            const double mean = total / double(pts.size());
            if (mean <= bound) pairs.emplace_back(mean, a, line);
        }
    }
    std::sort(pairs.begin(), pairs.end());
    std::vector<bool> usedPrev(prev.size(), false), done(next.size(), false);
    for (const auto& [d, a, b] : pairs) {
        if (done[a] || usedPrev[b] || prev[b].track < 0) continue;
        next[a].track = prev[b].track;
        done[a] = usedPrev[b] = true;
    }
    for (std::size_t a = 0; a < next.size(); ++a)
        if (!done[a]) next[a].track = nextId++;
}

}  // namespace pv
