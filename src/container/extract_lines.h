// Explicit PV lines as every front end gets them: tolerance, strength criterion and min swirl applied one way.
#pragma once
#include <optional>
#include <vector>

#include "container/pvb_file.h"
#include "core/extract.h"

namespace pv {

// What a user asks of an extraction (the CLI's extract flags, Python's keywords, the ParaView properties).
struct LineOptions {
    double tolerance = 1e-5;  // relative residual at which subdivision stops
    double minStrength = -1;  // < 0: the container's recorded criterion, else kDefaultMinStrength
    double minSwirl = 0;      // per-point swirl threshold (keepSwirling)
};

// The cells a part's field set must reach beyond its owned box for extractFieldLines: ExtractPart's kPartMargin,
// and one cell more, because the strength criterion keeps a face when either of its two cells passes, so the
// faces on the field set's own border would be judged by one cell only.
constexpr int kLineMargin = kPartMargin + 1;

// Throws pv::Error (the CLI's words) unless the options are valid: a tolerance the extraction honours
// (checkTolerance), a finite criterion, a finite min swirl >= 0.
void checkLineOptions(const LineOptions& o);
// checkLineOptions, and a lattice pvcast can extract on: at least 2 nodes per axis, positive finite spacing within
// float32's reach (checkGeometry). Every extraction below checks this first; front ends that split their input
// (PVLines) call it before they split.
void checkLineInput(const Lattice& L, const LineOptions& o);

// The lines of a field set: Bernstein face flags, the strength criterion (o.minStrength, default
// kDefaultMinStrength; the rate from fs.vScale and the whole lattice's extent), subdivision to o.tolerance,
// then min swirl. With a part (fs covers the part's box and kLineMargin cells more, clipped, with fs.fScale and
// fs.vScale those of the whole lattice) the result holds the pieces of the whole lattice's lines that the part
// owns, and min swirl is not applied: it cuts whole lines, so joinLines applies it after the pieces are joined.
ExtractResult extractFieldLines(const FieldSet& fs, const LineOptions& o,
                                const std::optional<ExtractPart>& part = std::nullopt);

// A container's lines in cells [z0, z1) along z (z1 < 0: to the end), extracted in z-slabs of `slabCells` cells
// from the bricks of each slab only (never the dense grid), the faces restricted to the mask's active cells, the
// strength criterion defaulting to the container's recorded one (a lower one gets a note in `notes`), then joined
// across slabs and cut by min swirl. Equal to the dense extraction of the whole container up to the order and
// direction of lines and where a loop starts; lines leaving [z0, z1) end on its bounding faces, and min swirl is
// applied only when [z0, z1) is the whole lattice (a piece of a larger range is a piece; see extractFieldLines).
ExtractResult extractContainerLines(const PvbFile& f, const LineOptions& o, int z0 = 0, int z1 = -1, int slabCells = 32);

// Pieces that end at the same point joined into lines, then cut by min swirl: the last step of a split extraction.
std::vector<PolyLine> joinLines(std::vector<PolyLine> pieces, const LineOptions& o);

}  // namespace pv
