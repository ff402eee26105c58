// Links face points that share a cell, best-continuing pairs first, and walks the links into polylines.
#include "core/extract_chain.h"

#include <algorithm>
#include <cmath>

namespace pv {
namespace extract {

namespace {

// How well the segment a-b continues the line: tangent agreement at both ends, and short segments preferred.
double linkScore(const FacePoint& a, const FacePoint& b) {
    double d[3], len = 0;
    for (int k = 0; k < 3; ++k) { d[k] = b.p[k] - a.p[k]; len += d[k] * d[k]; }
    len = std::sqrt(len);
    if (len <= 0) return -1;
    double ta = 0, tb = 0;
    for (int k = 0; k < 3; ++k) { ta += a.tangent[k] * d[k] / len; tb += b.tangent[k] * d[k] / len; }
    return 0.5 * (std::abs(ta) + std::abs(tb)) - 0.25 * len / std::sqrt(3.0);
}


}  // namespace

std::vector<Link> linkCells(const std::vector<FacePoint>& pts, std::vector<std::pair<std::size_t, int>>& cellOf) {
    std::sort(cellOf.begin(), cellOf.end());
    cellOf.erase(std::unique(cellOf.begin(), cellOf.end()), cellOf.end());
    std::vector<Link> links;
    for (std::size_t s = 0; s < cellOf.size();) {
        std::size_t e = s;
        while (e < cellOf.size() && cellOf[e].first == cellOf[s].first) ++e;
        std::size_t n = e - s;
        if (n == 2) {
            int a = cellOf[s].second, b = cellOf[s + 1].second;
            links.push_back({a, b, linkScore(pts[a], pts[b]), cellOf[s].first});
        } else if (n > 2) {
            std::vector<Link> cand;
            for (std::size_t i = s; i < e; ++i)
                for (std::size_t j = i + 1; j < e; ++j) {
                    int a = cellOf[i].second, b = cellOf[j].second;
                    cand.push_back({a, b, linkScore(pts[a], pts[b]), cellOf[s].first});
                }
            std::stable_sort(cand.begin(), cand.end(), [](const Link& x, const Link& y) { return x.score > y.score; });
            std::vector<int> used;
            for (const Link& l : cand) {
                if (std::find(used.begin(), used.end(), l.a) != used.end() ||
                    std::find(used.begin(), used.end(), l.b) != used.end())
                    continue;
                links.push_back(l);
                used.push_back(l.a);
                used.push_back(l.b);
            }
        }
        s = e;
    }
    return links;
}


std::vector<PolyLine> walk(const std::vector<FacePoint>& pts, std::vector<Link> links, const Lattice& L,
                           const std::function<bool(std::size_t)>& ownsCell, const std::vector<char>& ownsPoint) {
    // A point on a cell edge or corner can collect more than two links; keep the two that fit the line best.
    std::stable_sort(links.begin(), links.end(), [](const Link& x, const Link& y) { return x.score > y.score; });
    std::vector<std::vector<int>> adj(pts.size());
    std::vector<Link> kept;
    for (const Link& l : links) {
        if (adj[l.a].size() >= 2 || adj[l.b].size() >= 2) continue;
        adj[l.a].push_back(int(kept.size()));
        adj[l.b].push_back(int(kept.size()));
        kept.push_back(l);
    }
    std::vector<char> linked(pts.size(), 0);
    for (const Link& l : kept) linked[l.a] = linked[l.b] = 1;
    kept.erase(std::remove_if(kept.begin(), kept.end(), [&](const Link& l) { return !ownsCell(l.cell); }), kept.end());
    for (auto& a : adj) a.clear();
    for (std::size_t li = 0; li < kept.size(); ++li) {
        adj[kept[li].a].push_back(int(li));
        adj[kept[li].b].push_back(int(li));
    }
    std::vector<char> usedLink(kept.size(), 0), seen(pts.size(), 0);
    std::vector<PolyLine> lines;
    auto emit = [&](int start) {
        PolyLine pl;
        int cur = start;
        while (true) {
            seen[cur] = 1;
            const FacePoint& fp = pts[cur];
            pl.points.push_back(L.world(fp.at[0], fp.at[1], fp.at[2]));
            pl.cls.push_back(fp.cls);
            pl.swirl.push_back(fp.swirl);
            pl.residual.push_back(fp.residual);
            int next = -1;
            for (int li : adj[cur])
                if (!usedLink[li]) {
                    usedLink[li] = 1;
                    next = kept[li].a == cur ? kept[li].b : kept[li].a;
                    break;
                }
            if (next < 0) break;
            if (next == start) { pl.closed = true; break; }
            cur = next;
        }
        lines.push_back(std::move(pl));
    };
    for (std::size_t i = 0; i < pts.size(); ++i)
        if (!seen[i] && (adj[i].size() == 1 || (!linked[i] && ownsPoint[i]))) emit(int(i));
    for (std::size_t i = 0; i < pts.size(); ++i)
        if (!seen[i] && !adj[i].empty()) emit(int(i));
    return lines;
}


}  // namespace extract
}  // namespace pv
