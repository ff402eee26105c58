// Operations on extracted lines after extraction: joining the pieces of a split extraction, the swirl threshold.
#pragma once
#include <cstddef>
#include <functional>
#include <vector>

#include "core/extract.h"
#include "core/grid.h"

namespace pv {

// Joins pieces that end at the same point (equal bits, as pieces of one extraction split by ExtractPart end) into
// lines; a chain that comes back to its own start becomes a closed line. Lone points and closed pieces pass as they
// are. Pieces keep their order of first appearance; a joined line runs in the direction of its first piece.
std::vector<PolyLine> joinPieces(std::vector<PolyLine> pieces);

// The same join planned from the pieces' ends alone, so that pieces spread over processes can be joined where they
// lie: every process plans from the same list of ends, and each joined line is assembled by whoever is to hold it.
struct PieceEnds {
    Vec3d first{0, 0, 0}, last{0, 0, 0};
    std::size_t points = 0;
    bool closed = false;
};
PieceEnds endsOf(const PolyLine& piece);
struct JoinStep {
    std::size_t piece;  // index into the list of ends
    bool reversed;      // the piece runs backwards in the joined line
};
struct JoinedLine {
    std::vector<JoinStep> steps;  // in order; the first step's piece starts the line
    bool closed = false;
};
// The lines joinPieces makes, in its order, as the pieces they are made of.
std::vector<JoinedLine> planJoins(const std::vector<PieceEnds>& ends);
// Line `j` from its pieces: `piece(i)` is piece i of the list planJoins was given.
PolyLine assemble(const JoinedLine& j, const std::function<const PolyLine&(std::size_t)>& piece);

// Whether a piece of a part's extraction may continue in another part: an end of it lies within a voxel of a face
// of the part's owned box that is not the whole lattice's border. The shared end of two pieces is a face point of
// a cell on either side, near that face but not always on it (a root merged across a cell edge); a false "yes" only
// costs the piece's ends in the join's all-gather.
bool reachesPartBorder(const PolyLine& piece, const ExtractPart& part);

// The join of pieces held by several ranks: rank r offers ends[r] (the ends of its pieces that may continue
// elsewhere, reachesPartBorder), every rank plans from the same lists, and each joined line lives on the rank that
// holds its first piece, which receives the line's other pieces and assembles it (see vtkPVLinesFilter).
struct DistributedJoin {
    std::vector<JoinedLine> lines;         // over the ranks' ends concatenated in rank order
    std::vector<int> owner;                // per line, the rank that assembles and keeps it
    std::vector<std::size_t> rankOffset;   // rank r's ends start at rankOffset[r] (rankOffset[ranks]: the total)
    int rankOf(std::size_t piece) const;
};
DistributedJoin planDistributedJoin(const std::vector<std::vector<PieceEnds>>& ends);

// Keeps the points whose swirling strength is at least `minSwirl` (the render filter's --min-swirl, per point):
// a line is cut where its points fall below, a closed line whose points all pass stays closed. No-op for <= 0.
void keepSwirling(std::vector<PolyLine>& lines, double minSwirl);

}  // namespace pv
