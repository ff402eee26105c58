// Connected runs of candidate cells, labelled plane by plane with union-find, for the strength hysteresis.
#include "core/cell_components.h"

#include <algorithm>

namespace pv {

CellComponents::CellComponents(const Dims& cells) : cells_(cells) {}

int CellComponents::find(int a) const {
    while (parent_[std::size_t(a)] != a) {
        parent_[std::size_t(a)] = parent_[std::size_t(parent_[std::size_t(a)])];
        a = parent_[std::size_t(a)];
    }
    return a;
}

void CellComponents::unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a > b) std::swap(a, b);
    parent_[std::size_t(b)] = a;  // the smaller label wins: the labelling does not depend on the order of unions
    strong_[std::size_t(a)] |= strong_[std::size_t(b)];
}

int CellComponents::labelAt(const Run* row, const Run* end, int i) {
    const Run* r = std::upper_bound(row, end, i, [](int x, const Run& q) { return x < q.x0; }) - 1;
    return r->label;
}

void CellComponents::addPlane(const BitPlane& cand, const BitPlane& strong, const BitPlane& faceX,
                              const BitPlane& faceY, const BitPlane& faceZ) {
    const int k = int(planes_.size());
    std::vector<Run> runs;
    std::vector<int> starts(std::size_t(cand.ny) + 1, 0);
    for (int j = 0; j < cand.ny; ++j) {
        starts[std::size_t(j)] = int(runs.size());
        const std::uint64_t* c = cand.row(j);
        int i = 0;
        while (i < cand.nx) {
            // The next candidate from i, then the end of its run: candidates joined by x-faces that may vanish.
            int w = i >> 6;
            std::uint64_t word = c[w] & (~std::uint64_t(0) << (i & 63));
            while (word == 0 && ++w < cand.words) word = c[w];
            if (word == 0) break;
            const int x0 = 64 * w + __builtin_ctzll(word);
            int x1 = x0;
            bool isStrong = strong.get(x0, j);
            while (x1 + 1 < cand.nx && cand.get(x1 + 1, j) && faceX.get(x1 + 1, j)) {
                ++x1;
                isStrong = isStrong || strong.get(x1, j);
            }
            const int label = int(parent_.size());
            parent_.push_back(label);
            strong_.push_back(isStrong ? 1 : 0);
            runs.push_back({j, x0, x1, label});
            i = x1 + 1;
        }
    }
    starts[std::size_t(cand.ny)] = int(runs.size());
    // A run's cells join the candidates below them (row j - 1) and behind them (plane k - 1) through the faces that
    // may vanish between them.
    const bool havePrev = k > 0;
    for (const Run& r : runs)
        for (int i = r.x0; i <= r.x1; ++i) {
            if (r.j > 0 && cand.get(i, r.j - 1) && faceY.get(i, r.j))
                unite(r.label, labelAt(runs.data() + starts[std::size_t(r.j - 1)], runs.data() + starts[std::size_t(r.j)], i));
            if (havePrev && prev_.get(i, r.j) && faceZ.get(i, r.j)) {
                const std::vector<Run>& pr = planes_.back();
                const std::vector<int>& ps = rowStart_.back();
                unite(r.label, labelAt(pr.data() + ps[std::size_t(r.j)], pr.data() + ps[std::size_t(r.j) + 1], i));
            }
        }
    planes_.push_back(std::move(runs));
    rowStart_.push_back(std::move(starts));
    prev_ = cand;
}

void CellComponents::resolve() {
    for (std::size_t a = 0; a < parent_.size(); ++a) strong_[std::size_t(find(int(a)))] |= strong_[a];
    keptCells_ = droppedCells_ = 0;
    for (const auto& runs : planes_)
        for (const Run& r : runs) (strong_[std::size_t(find(r.label))] ? keptCells_ : droppedCells_) += std::uint64_t(r.x1 - r.x0 + 1);
}

void CellComponents::plane(int k, BitPlane& kept, BitPlane& dropped) const {
    kept = BitPlane(cells_[0], cells_[1]);
    dropped = BitPlane(cells_[0], cells_[1]);
    for (const Run& r : planes_[std::size_t(k)]) {
        BitPlane& p = strong_[std::size_t(find(r.label))] ? kept : dropped;
        for (int i = r.x0; i <= r.x1; ++i) p.set(i, r.j);
    }
}

}  // namespace pv
