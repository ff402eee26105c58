// The strength criterion's hysteresis: connected groups of candidate cells, kept whole when one of them is strong.
#pragma once
#include <cstdint>
#include <vector>

#include "core/cell_bits.h"
#include "core/grid.h"

namespace pv {

// Cells that may hold a line and pass the weak threshold are candidates; candidates joined by faces that may hold
// a root of the line (the face test's own flags: a line leaves a cell through such a face) form a group, one
// line's cells or a few lines'. A group is kept when any of its cells passes the strong threshold, else dropped
// whole: a weak line goes entirely instead of breaking into the pieces where it happens to pass, and a strong line
// keeps its cells down to the weak threshold, which trims its weak ends. Joining only through such faces keeps the
// clouds of candidates beside the lines (the face test is conservative) from merging every line into one group.
// The dense mask and the streaming converter both run this one class, plane by plane, so they agree bit for bit.
// Memory: a few words per run of candidates along x, never per cell.
class CellComponents {
public:
    explicit CellComponents(const Dims& cells);

    // Cell plane k, in order 0, 1, ...: its candidates and, a subset of them, its strong cells; and the faces that
    // may vanish: faceX bit (i, j) for the x-face at node i of cell row j, faceY bit (i, j) for the y-face at node
    // row j under cell i, faceZ bit (i, j) for the z-face below cell (i, j) (at node plane k).
    void addPlane(const BitPlane& candidates, const BitPlane& strong, const BitPlane& faceX, const BitPlane& faceY,
                  const BitPlane& faceZ);
    // After the last plane: which groups hold a strong cell.
    void resolve();
    // Cell plane k's candidates in kept groups, and those in dropped groups.
    void plane(int k, BitPlane& kept, BitPlane& dropped) const;
    std::uint64_t keptCells() const { return keptCells_; }
    std::uint64_t droppedCells() const { return droppedCells_; }

private:
    struct Run {
        int j, x0, x1;  // cells [x0, x1] of row j
        int label;
    };
    int find(int a) const;
    void unite(int a, int b);
    // The label of the run holding cell i among `row`'s runs (sorted by x0), which must hold it.
    static int labelAt(const Run* row, const Run* end, int i);

    Dims cells_;
    std::vector<std::vector<Run>> planes_;     // runs per plane, by row then x
    std::vector<std::vector<int>> rowStart_;   // per plane: index of each row's first run, ny + 1 entries
    BitPlane prev_;                            // the last plane's candidates
    mutable std::vector<int> parent_;
    std::vector<std::uint8_t> strong_;         // per label; at its root after resolve()
    std::uint64_t keptCells_ = 0, droppedCells_ = 0;
};

}  // namespace pv
