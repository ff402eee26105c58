// extractFieldLines and extractContainerLines: the checks, the strength criterion, subdivision and min swirl.
#include "container/extract_lines.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "container/box_fields.h"
#include "container/strength.h"
#include "core/cancel.h"
#include "core/error.h"
#include "core/lattice_check.h"
#include "core/line_pieces.h"
#include "core/mask.h"

namespace pv {

void checkLineOptions(const LineOptions& o) {
    checkTolerance(o.tolerance);
    checkMinStrength(o.minStrength);
    if (!(o.minSwirl >= 0 && std::isfinite(o.minSwirl))) throw Error("--min-swirl must be a finite number >= 0");
}

void checkLineInput(const Lattice& L, const LineOptions& o) {
    checkLineOptions(o);
    checkGeometry(L);
}

namespace {

// Subdivision over `faces` after the strength criterion `minStrength` (resolved, >= 0) has cleared the faces whose
// cells are both weak; the rate's extent is the whole lattice's. With `active` (a container's mask, whose strength
// groups the converter resolved over the whole field) the candidates the mask holds are kept.
ExtractResult extractFaces(const FieldSet& fs, FaceFlags& faces, double minStrength, const LineOptions& o,
                           const std::optional<ExtractPart>& part,
                           const std::function<bool(int, int, int)>& active = {}) {
    const Lattice& whole = part ? part->whole : fs.v.lattice;
    keepStrongFaces(faces, fs, strengthRate(minStrength, fs.vScale, whole), active);
    ExtractOptions eo;
    eo.tolerance = o.tolerance;
    eo.cubic = o.cubic;
    eo.part = part;
    return extractLines(fs, faces, eo);
}

}  // namespace

ExtractResult extractFieldLines(const FieldSet& fs, const LineOptions& o, const std::optional<ExtractPart>& part) {
    checkLineInput(part ? part->whole : fs.v.lattice, o);
    FaceFlags faces = computeFaceFlags(fs);
    ExtractResult r = extractFaces(fs, faces, resolveMinStrength(o.minStrength, -1), o, part);
    if (!part) keepSwirling(r.lines, o.minSwirl);
    return r;
}

ExtractResult extractContainerLines(const PvbFile& f, const LineOptions& o, int z0, int z1, int slabCells) {
    const PvbInfo& info = f.info();
    const Lattice& W = info.lattice;
    const Dims& d = W.dims;
    checkLineInput(W, o);
    if (z1 < 0) z1 = d[2] - 1;
    if (z0 < 0 || z1 > d[2] - 1 || z0 > z1 || slabCells < 1)
        throw Error("extractContainerLines: cells [" + std::to_string(z0) + ", " + std::to_string(z1) +
                    ") are not a range of the container's " + std::to_string(d[2] - 1) + " cell layers");
    // A slab's fields (v, w, context) and face flags, about 8 floats per node: refused from the header's dims
    // before anything is allocated, as the dense path refuses a lattice the machine cannot hold.
    checkDims({d[0], d[1], std::min(d[2], slabCells + 2 * kLineMargin + 1)}, 8);
    const double minStrength = resolveMinStrength(o.minStrength, info.minStrength);
    ExtractResult all;
    const std::string note = strengthNote(o.minStrength, info.minStrength);
    if (!note.empty()) all.notes.push_back(note);
    std::vector<PolyLine> pieces;
    for (int c0 = z0; c0 < z1; c0 += slabCells) {
        checkCancelled();
        const int c1 = std::min(z1, c0 + slabCells);
        // Nodes of the slab's cells and kLineMargin cells either side.
        const int n0 = std::max(0, c0 - kLineMargin), n1 = std::min(d[2] - 1, c1 + kLineMargin);
        const NodeBox box{{0, 0, n0}, {d[0], d[1], n1 - n0 + 1}};
        FieldSet fs = boxFields(f, box);
        FaceFlags faces = computeFaceFlags(fs);
        restrictToActive(faces, f, box.lo);
        ExtractResult r = extractFaces(fs, faces, minStrength, o,
                                       ExtractPart{W, box.lo, {0, 0, c0}, {d[0] - 1, d[1] - 1, c1}},
                                       maskActive(f, box.lo));
        all.facesTested += r.facesTested;
        all.facesKept += r.facesKept;
        all.facePoints += r.facePoints;
        all.facesDegenerate += r.facesDegenerate;
        for (PolyLine& l : r.lines) pieces.push_back(std::move(l));
    }
    if (z0 == 0 && z1 == d[2] - 1) all.lines = joinLines(std::move(pieces), o);
    else all.lines = joinPieces(std::move(pieces));
    return all;
}

std::vector<PolyLine> joinLines(std::vector<PolyLine> pieces, const LineOptions& o) {
    std::vector<PolyLine> lines = joinPieces(std::move(pieces));
    keepSwirling(lines, o.minSwirl);
    return lines;
}

}  // namespace pv
