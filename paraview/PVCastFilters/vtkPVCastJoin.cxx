// pvcastJoinAcrossRanks: an all-gather of piece ends, one shared join plan, then each line's pieces gathered to it.
#include "vtkPVCastJoin.h"

#include <map>

#include "core/line_pieces.h"
#include "vtkMultiProcessController.h"

namespace {

// What a rank tells every other about a piece it offers: its ends, its point count and whether it is closed.
constexpr int kEndDoubles = 8;
// What a piece costs in transit: per point x, y, z, class, swirl, residual (all exact in double).
constexpr int kPointDoubles = 6;

void pack(const pv::PolyLine& p, std::vector<double>& out) {
    for (std::size_t i = 0; i < p.points.size(); ++i) {
        out.insert(out.end(), p.points[i].begin(), p.points[i].end());
        out.push_back(p.cls[i]);
        out.push_back(p.swirl[i]);
        out.push_back(p.residual[i]);
    }
}

pv::PolyLine unpack(const double* d, std::size_t points) {
    pv::PolyLine p;
    for (std::size_t i = 0; i < points; ++i, d += kPointDoubles) {
        p.points.push_back({d[0], d[1], d[2]});
        p.cls.push_back(int(d[3]));
        p.swirl.push_back(float(d[4]));
        p.residual.push_back(float(d[5]));
    }
    return p;
}

}  // namespace

std::vector<pv::PolyLine> pvcastJoinAcrossRanks(std::vector<pv::PolyLine> pieces, const pv::ExtractPart& part,
                                                bool hasPart, vtkMultiProcessController* controller) {
    const int ranks = controller->GetNumberOfProcesses(), me = controller->GetLocalProcessId();
    const std::size_t n = static_cast<std::size_t>(ranks);
    // The pieces this rank offers, and their ends for everyone.
    std::vector<std::size_t> offered;
    std::vector<double> mine;
    for (std::size_t i = 0; hasPart && i < pieces.size(); ++i) {
        if (!pv::reachesPartBorder(pieces[i], part)) continue;
        offered.push_back(i);
        const pv::PieceEnds e = pv::endsOf(pieces[i]);
        mine.insert(mine.end(), e.first.begin(), e.first.end());
        mine.insert(mine.end(), e.last.begin(), e.last.end());
        mine.push_back(double(e.points));
        mine.push_back(e.closed ? 1 : 0);
    }
    long long count = (long long)(mine.size());
    std::vector<long long> counts(n, 0);
    controller->AllGather(&count, counts.data(), 1);
    std::vector<vtkIdType> lengths(n), offsets(n);
    vtkIdType total = 0;
    for (int r = 0; r < ranks; ++r) {
        lengths[std::size_t(r)] = vtkIdType(counts[std::size_t(r)]);
        offsets[std::size_t(r)] = total;
        total += lengths[std::size_t(r)];
    }
    std::vector<double> all(std::size_t(total) + 1);
    controller->AllGatherV(mine.data(), all.data(), vtkIdType(mine.size()), lengths.data(), offsets.data());
    std::vector<std::vector<pv::PieceEnds>> ends(n);
    std::vector<std::size_t> sizes;  // points per piece, in the plan's numbering (the ranks' lists concatenated)
    for (int r = 0; r < ranks; ++r)
        for (vtkIdType q = offsets[std::size_t(r)]; q < offsets[std::size_t(r)] + lengths[std::size_t(r)]; q += kEndDoubles) {
            const double* d = all.data() + q;
            ends[std::size_t(r)].push_back({{d[0], d[1], d[2]}, {d[3], d[4], d[5]}, std::size_t(d[6]), d[7] != 0});
            sizes.push_back(std::size_t(d[6]));
        }
    const pv::DistributedJoin plan = pv::planDistributedJoin(ends);
    auto points = [&](std::size_t piece) { return sizes[piece]; };

    // One gather per receiving rank d: every rank sends the pieces of d's lines it holds, in line and step order,
    // and d knows every length from the plan.
    std::map<std::size_t, pv::PolyLine> received;
    for (int d = 0; d < ranks; ++d) {
        std::vector<double> send;
        std::vector<vtkIdType> from(n, 0), at(n, 0);
        std::vector<std::size_t> order;  // the pieces d receives, in the order they arrive
        for (std::size_t j = 0; j < plan.lines.size(); ++j) {
            if (plan.owner[j] != d) continue;
            for (const pv::JoinStep& s : plan.lines[j].steps) {
                const int r = plan.rankOf(s.piece);
                if (r == d) continue;
                from[std::size_t(r)] += vtkIdType(kPointDoubles * points(s.piece));
                order.push_back(s.piece);
                if (r == me) pack(pieces[offered[s.piece - plan.rankOffset[std::size_t(me)]]], send);
            }
        }
        vtkIdType sum = 0;
        for (int r = 0; r < ranks; ++r) {
            at[std::size_t(r)] = sum;
            sum += from[std::size_t(r)];
        }
        if (sum == 0) continue;  // every rank knows d receives nothing
        std::vector<double> got(me == d ? std::size_t(sum) : 1);
        controller->GatherV(send.data(), got.data(), vtkIdType(send.size()), from.data(), at.data(), d);
        if (me != d) continue;
        std::vector<vtkIdType> next = at;  // the pieces from each rank arrive in `order`
        for (std::size_t piece : order) {
            vtkIdType& q = next[std::size_t(plan.rankOf(piece))];
            received[piece] = unpack(got.data() + q, points(piece));
            q += vtkIdType(kPointDoubles * points(piece));
        }
    }

    // This rank's lines: the pieces it did not offer, and the joined lines it owns.
    std::vector<char> isOffered(pieces.size(), 0);
    for (std::size_t i : offered) isOffered[i] = 1;
    std::vector<pv::PolyLine> out;
    for (std::size_t i = 0; i < pieces.size(); ++i)
        if (!isOffered[i]) out.push_back(std::move(pieces[i]));
    const std::size_t base = plan.rankOffset[std::size_t(me)];
    for (std::size_t j = 0; j < plan.lines.size(); ++j) {
        if (plan.owner[j] != me) continue;
        out.push_back(pv::assemble(plan.lines[j], [&](std::size_t piece) -> const pv::PolyLine& {
            return plan.rankOf(piece) == me ? pieces[offered[piece - base]] : received.at(piece);
        }));
    }
    return out;
}

std::vector<pv::PolyLine> pvcastGatherLines(const std::vector<pv::PolyLine>& mine,
                                            vtkMultiProcessController* controller, std::size_t& first) {
    const int ranks = controller->GetNumberOfProcesses(), me = controller->GetLocalProcessId();
    const std::size_t n = static_cast<std::size_t>(ranks);
    // Per line: its point count, closed, track id, then its points as pack writes them.
    std::vector<double> send;
    for (const pv::PolyLine& l : mine) {
        send.push_back(double(l.points.size()));
        send.push_back(l.closed ? 1 : 0);
        send.push_back(double(l.track));
        pack(l, send);
    }
    long long sizes[2] = {(long long)(send.size()), (long long)(mine.size())};
    std::vector<long long> counts(2 * n, 0);
    controller->AllGather(sizes, counts.data(), 2);
    std::vector<vtkIdType> lengths(n), offsets(n);
    vtkIdType total = 0;
    first = 0;
    for (std::size_t r = 0; r < n; ++r) {
        lengths[r] = vtkIdType(counts[2 * r]);
        offsets[r] = total;
        total += lengths[r];
        if (int(r) < me) first += std::size_t(counts[2 * r + 1]);
    }
    std::vector<double> all(std::size_t(total) + 1);
    controller->AllGatherV(send.data(), all.data(), vtkIdType(send.size()), lengths.data(), offsets.data());
    std::vector<pv::PolyLine> out;
    for (vtkIdType q = 0; q < total;) {
        const std::size_t points = std::size_t(all[std::size_t(q)]);
        pv::PolyLine l = unpack(all.data() + q + 3, points);
        l.closed = all[std::size_t(q) + 1] != 0;
        l.track = (long long)(all[std::size_t(q) + 2]);
        out.push_back(std::move(l));
        q += 3 + vtkIdType(kPointDoubles * points);
    }
    return out;
}
