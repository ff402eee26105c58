// joinPieces by exact endpoint matching, and the per-point swirl threshold.
#include "core/line_pieces.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <utility>

namespace pv {

namespace {

// Exact point identity: the pieces' shared ends are computed by one formula from one root, so their bits agree.
struct PointKey {
    double x, y, z;
    bool operator<(const PointKey& o) const { return std::memcmp(this, &o, sizeof *this) < 0; }
};
PointKey keyOf(const Vec3d& p) { return {p[0], p[1], p[2]}; }

// Appends the points of `src` from its start (its end, when reversed) to `dst`, less the first `skipFirst`.
void appendRun(PolyLine& dst, const PolyLine& src, bool reversed, std::size_t skipFirst) {
    const std::size_t n = src.points.size();
    for (std::size_t q = skipFirst; q < n; ++q) {
        std::size_t i = reversed ? n - 1 - q : q;
        dst.points.push_back(src.points[i]);
        dst.cls.push_back(src.cls[i]);
        dst.swirl.push_back(src.swirl[i]);
        dst.residual.push_back(src.residual[i]);
    }
}

PolyLine slice(const PolyLine& l, std::size_t b, std::size_t e) {
    PolyLine r;
    r.points.assign(l.points.begin() + long(b), l.points.begin() + long(e));
    r.cls.assign(l.cls.begin() + long(b), l.cls.begin() + long(e));
    r.swirl.assign(l.swirl.begin() + long(b), l.swirl.begin() + long(e));
    r.residual.assign(l.residual.begin() + long(b), l.residual.begin() + long(e));
    return r;
}

}  // namespace

PieceEnds endsOf(const PolyLine& piece) {
    PieceEnds e;
    e.points = piece.points.size();
    e.closed = piece.closed;
    if (e.points) {
        e.first = piece.points.front();
        e.last = piece.points.back();
    }
    return e;
}

std::vector<JoinedLine> planJoins(const std::vector<PieceEnds>& pieces) {
    // Open pieces of two or more points meet at their ends; end 0 is the first point, end 1 the last.
    auto joinable = [&](std::size_t i) { return !pieces[i].closed && pieces[i].points >= 2; };
    std::multimap<PointKey, std::pair<std::size_t, int>> ends;
    for (std::size_t i = 0; i < pieces.size(); ++i)
        if (joinable(i)) {
            ends.insert({keyOf(pieces[i].first), {i, 0}});
            ends.insert({keyOf(pieces[i].last), {i, 1}});
        }
    // The other piece end at the same point as (piece i, end e), if any.
    auto partner = [&](std::size_t i, int e, std::size_t& j, int& f) {
        auto range = ends.equal_range(keyOf(e == 0 ? pieces[i].first : pieces[i].last));
        for (auto it = range.first; it != range.second; ++it)
            if (it->second != std::make_pair(i, e)) {
                j = it->second.first;
                f = it->second.second;
                return true;
            }
        return false;
    };
    std::vector<char> used(pieces.size(), 0);
    std::vector<JoinedLine> out;
    for (std::size_t s = 0; s < pieces.size(); ++s) {
        if (used[s]) continue;
        if (!joinable(s)) {
            used[s] = 1;
            out.push_back({{{s, false}}, pieces[s].closed});
            continue;
        }
        // Walk back from s's start to the first piece of its chain (or round a loop back to s).
        std::size_t first = s;
        int firstEnd = 0;  // the end of `first` the chain starts at
        for (;;) {
            std::size_t j;
            int f;
            if (!partner(first, firstEnd, j, f) || used[j]) break;
            if (j == s) {  // round a loop: start it at s
                first = s;
                firstEnd = 0;
                break;
            }
            first = j;
            firstEnd = 1 - f;
        }
        // Then forwards from there; each piece shares its first point with the previous one's last.
        JoinedLine line;
        std::size_t points = 0, cur = first;
        int curStart = firstEnd;
        for (;;) {
            used[cur] = 1;
            line.steps.push_back({cur, curStart == 1});
            points += pieces[cur].points - (line.steps.size() > 1 ? 1 : 0);
            std::size_t j;
            int f;
            if (!partner(cur, 1 - curStart, j, f)) break;
            if (used[j]) {
                // Back at the chain's first piece: a loop, whose last point repeats the first.
                line.closed = j == first && points > 2;
                break;
            }
            cur = j;
            curStart = f;
        }
        out.push_back(std::move(line));
    }
    return out;
}

PolyLine assemble(const JoinedLine& j, const std::function<const PolyLine&(std::size_t)>& piece) {
    const PolyLine& head = piece(j.steps.front().piece);
    if (head.closed || head.points.size() < 2) return head;  // a piece no other joins
    PolyLine line;
    for (const JoinStep& s : j.steps) appendRun(line, piece(s.piece), s.reversed, line.points.empty() ? 0 : 1);
    if (j.closed) {  // the last point repeats the first
        line.closed = true;
        line.points.pop_back();
        line.cls.pop_back();
        line.swirl.pop_back();
        line.residual.pop_back();
    }
    return line;
}

std::vector<PolyLine> joinPieces(std::vector<PolyLine> pieces) {
    std::vector<PieceEnds> ends;
    ends.reserve(pieces.size());
    for (const PolyLine& p : pieces) ends.push_back(endsOf(p));
    std::vector<PolyLine> out;
    for (const JoinedLine& j : planJoins(ends)) {
        if (j.steps.size() == 1 && !j.closed) out.push_back(std::move(pieces[j.steps[0].piece]));
        else out.push_back(assemble(j, [&](std::size_t i) -> const PolyLine& { return pieces[i]; }));
    }
    return out;
}

bool reachesPartBorder(const PolyLine& piece, const ExtractPart& part) {
    if (piece.closed || piece.points.size() < 2) return false;
    const Lattice& W = part.whole;
    for (const Vec3d& p : {piece.points.front(), piece.points.back()})
        for (int a = 0; a < 3; ++a) {
            const double voxel = (p[std::size_t(a)] - W.origin[std::size_t(a)]) / W.spacing[std::size_t(a)];
            for (int face : {part.ownedLo[a], part.ownedHi[a]})
                if (face > 0 && face < W.dims[a] - 1 && std::abs(voxel - face) <= 1) return true;
        }
    return false;
}

int DistributedJoin::rankOf(std::size_t piece) const {
    return int(std::upper_bound(rankOffset.begin(), rankOffset.end(), piece) - rankOffset.begin()) - 1;
}

DistributedJoin planDistributedJoin(const std::vector<std::vector<PieceEnds>>& ends) {
    DistributedJoin d;
    std::vector<PieceEnds> all;
    for (const auto& r : ends) {
        d.rankOffset.push_back(all.size());
        all.insert(all.end(), r.begin(), r.end());
    }
    d.rankOffset.push_back(all.size());
    d.lines = planJoins(all);
    for (const JoinedLine& l : d.lines) d.owner.push_back(d.rankOf(l.steps.front().piece));
    return d;
}

void keepSwirling(std::vector<PolyLine>& lines, double minSwirl) {
    if (!(minSwirl > 0)) return;
    std::vector<PolyLine> out;
    for (PolyLine& l : lines) {
        const std::size_t n = l.points.size();
        auto pass = [&](std::size_t i) { return double(l.swirl[i]) >= minSwirl; };
        std::size_t firstFail = 0;
        while (firstFail < n && pass(firstFail)) ++firstFail;
        if (firstFail == n) {
            out.push_back(std::move(l));
            continue;
        }
        // A closed line is cut open at a failing point: start the runs just after it, so none wraps.
        std::size_t start = l.closed ? firstFail + 1 : 0;
        PolyLine ring;
        const PolyLine* src = &l;
        if (l.closed) {
            ring = slice(l, start % n, n);
            PolyLine head = slice(l, 0, start % n);
            appendRun(ring, head, false, 0);
            src = &ring;
        }
        std::size_t i = 0;
        while (i < n) {
            while (i < n && double(src->swirl[i]) < minSwirl) ++i;
            std::size_t b = i;
            while (i < n && double(src->swirl[i]) >= minSwirl) ++i;
            if (i > b) out.push_back(slice(*src, b, i));
        }
    }
    lines = std::move(out);
}

}  // namespace pv
