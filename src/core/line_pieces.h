// Operations on extracted lines after extraction: joining the pieces of a split extraction, the swirl threshold.
#pragma once
#include <vector>

#include "core/extract.h"

namespace pv {

// Joins pieces that end at the same point (equal bits, as pieces of one extraction split by ExtractPart end) into
// lines; a chain that comes back to its own start becomes a closed line. Lone points and closed pieces pass as they
// are. Pieces keep their order of first appearance; a joined line runs in the direction of its first piece.
std::vector<PolyLine> joinPieces(std::vector<PolyLine> pieces);

// Keeps the points whose swirling strength is at least `minSwirl` (the render filter's --min-swirl, per point):
// a line is cut where its points fall below, a closed line whose points all pass stays closed. No-op for <= 0.
void keepSwirling(std::vector<PolyLine>& lines, double minSwirl);

}  // namespace pv
