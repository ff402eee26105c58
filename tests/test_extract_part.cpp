// Extraction split into parts (ExtractPart, derivePart) gives the whole lattice's lines point for point, and
// joinPieces / keepSwirling do what they say (containers and the strength criterion: test_extract_lines.cpp).
#include <algorithm>
#include <catch2/catch.hpp>
#include <map>
#include <set>
#include <tuple>

#include "core/error.h"
#include "core/extract.h"
#include "core/field_part.h"
#include "core/generators.h"
#include "core/line_pieces.h"
#include "test_util.h"

using namespace pv;

namespace {

using Point = std::tuple<double, double, double>;
Point key(const Vec3d& p) { return {p[0], p[1], p[2]}; }

// A line's points and data, in one direction and (for loops) from one start, so equal lines compare equal.
std::vector<std::tuple<Point, int, float, float>> canonical(const PolyLine& l) {
    std::vector<std::tuple<Point, int, float, float>> s;
    for (std::size_t i = 0; i < l.points.size(); ++i) s.emplace_back(key(l.points[i]), l.cls[i], l.swirl[i], l.residual[i]);
    if (l.closed && !s.empty()) {
        std::rotate(s.begin(), std::min_element(s.begin(), s.end()), s.end());
        auto r = s;
        std::reverse(r.begin() + 1, r.end());
        return std::min(s, r);
    }
    auto r = s;
    std::reverse(r.begin(), r.end());
    return std::min(s, r);
}

std::multiset<std::pair<bool, std::vector<std::tuple<Point, int, float, float>>>> lineSet(const std::vector<PolyLine>& ls) {
    std::multiset<std::pair<bool, std::vector<std::tuple<Point, int, float, float>>>> s;
    for (const auto& l : ls) s.insert({l.closed, canonical(l)});
    return s;
}

// Segments as unordered point pairs (a loop's closing one included), and lone points.
std::multiset<std::pair<Point, Point>> segments(const std::vector<PolyLine>& ls) {
    std::multiset<std::pair<Point, Point>> s;
    for (const auto& l : ls) {
        const std::size_t n = l.points.size();
        if (n == 1) s.insert({key(l.points[0]), key(l.points[0])});
        for (std::size_t i = 0; i + 1 < n + (l.closed ? 1 : 0) && n > 1; ++i) {
            Point a = key(l.points[i]), b = key(l.points[(i + 1) % n]);
            s.insert({std::min(a, b), std::max(a, b)});
        }
    }
    return s;
}

// Splits the cells along each axis at the given cuts and extracts every part from a field set derived on the part's
// box plus exactly the derivatives' reach (less would throw), with the whole lattice's fScale and velocity unit.
std::vector<ExtractResult> extractParts(const Grid& v, const WChoice& w, const FieldSet& whole, const std::vector<int> cuts[3]) {
    const Lattice& L = v.lattice;
    std::vector<int> edges[3];
    for (int a = 0; a < 3; ++a) {
        edges[a] = {0};
        edges[a].insert(edges[a].end(), cuts[a].begin(), cuts[a].end());
        edges[a].push_back(L.dims[a] - 1);
    }
    std::vector<ExtractResult> parts;
    for (std::size_t z = 0; z + 1 < edges[2].size(); ++z)
        for (std::size_t y = 0; y + 1 < edges[1].size(); ++y)
            for (std::size_t x = 0; x + 1 < edges[0].size(); ++x) {
                ExtractPart part;
                part.whole = L;
                const std::size_t at[3] = {x, y, z};
                NodeBox box;
                for (int a = 0; a < 3; ++a) {
                    part.ownedLo[a] = edges[a][at[a]];
                    part.ownedHi[a] = edges[a][at[a] + 1];
                    box.lo[a] = std::max(0, part.ownedLo[a] - kPartMargin);
                    box.size[a] = std::min(L.dims[a] - 1, part.ownedHi[a] + kPartMargin) - box.lo[a] + 1;
                }
                part.offset = box.lo;
                const NodeBox in = grow(box, derivativeReach(w.kind), L.dims);
                std::vector<float> vin(3 * in.nodeCount());
                for (int k = 0; k < in.size[2]; ++k)
                    for (int j = 0; j < in.size[1]; ++j)
                        for (int i = 0; i < in.size[0]; ++i)
                            std::copy_n(v.at(in.lo[0] + i, in.lo[1] + j, in.lo[2] + k), 3,
                                        &vin[3 * ((std::size_t(k) * in.size[1] + j) * in.size[0] + i)]);
                // One node plane less reach, on an axis where that cuts something off, is refused before any read.
                const NodeBox less = grow(box, derivativeReach(w.kind) - 1, L.dims);
                if (derivativeReach(w.kind) > 0 && !less.contains(in))
                    CHECK_THROWS_AS(derivePart(L, vin.data(), less, box, w.kind, nullptr, false), Error);
                FieldSet fs = derivePart(L, vin.data(), in, box, w.kind, nullptr, false, whole.vUnit);
                fs.fScale = whole.fScale;
                ExtractOptions o;
                o.part = part;
                parts.push_back(extractLines(fs, computeFaceFlags(fs), o));
            }
    return parts;
}

void requireSameAsWhole(const ExtractResult& whole, const std::vector<ExtractResult>& parts) {
    std::vector<PolyLine> pieces;
    std::size_t tested = 0, kept = 0, points = 0;
    std::multiset<std::pair<Point, Point>> segs;
    for (const auto& p : parts) {
        tested += p.facesTested;
        kept += p.facesKept;
        points += p.facePoints;
        auto s = segments(p.lines);
        segs.insert(s.begin(), s.end());
        pieces.insert(pieces.end(), p.lines.begin(), p.lines.end());
    }
    CHECK(tested == whole.facesTested);
    CHECK(kept == whole.facesKept);
    CHECK(points == whole.facePoints);
    CHECK(segs == segments(whole.lines));  // every segment in exactly one part
    CHECK(pieces.size() > whole.lines.size());  // the lines were really split
    CHECK(lineSet(joinPieces(pieces)) == lineSet(whole.lines));
}

}  // namespace

TEST_CASE("lines of parts equal the whole lattice's, point for point, for w = a and w = b", "[extract][part]") {
    SECTION("Stuart, w = a, three z-slabs") {
        Grid v = generate("stuart", {40, 24, 36});
        FieldSet fs = deriveFields(v, WChoice::parse("a"));
        ExtractResult whole = extractLines(fs, computeFaceFlags(fs));
        REQUIRE(whole.lines.size() == 3);
        for (const auto& l : whole.lines)
            for (const auto& p : l.points)
                CHECK(pvtest::nearestLine(v.lattice, p, pvtest::stuartLines()) < pvtest::kStuartMaxVoxels);
        std::vector<int> cuts[3] = {{}, {}, {11, 23}};
        requireSameAsWhole(whole, extractParts(v, WChoice::parse("a"), fs, cuts));
    }
    SECTION("tornado and ABC (3D flows, whose J has no zero row), w = a and b, blocks") {
        for (const char* name : {"tornado", "abc"})
            for (const char* w : {"a", "b"}) {
                Grid v = generate(name, {26, 22, 30});
                FieldSet fs = deriveFields(v, WChoice::parse(w));
                ExtractResult whole = extractLines(fs, computeFaceFlags(fs));
                REQUIRE(!whole.lines.empty());
                std::vector<int> cuts[3] = {{13}, {}, {9, 20}};
                requireSameAsWhole(whole, extractParts(v, WChoice::parse(w), fs, cuts));
            }
    }
    SECTION("moving center, w = b, blocks split along every axis") {
        Grid v = generate("moving-center", {24, 24, 30});
        FieldSet fs = deriveFields(v, WChoice::parse("b"));
        ExtractResult whole = extractLines(fs, computeFaceFlags(fs));
        REQUIRE(whole.lines.size() == 1);
        for (const auto& p : whole.lines[0].points)
            CHECK(pvtest::nearestLine(v.lattice, p, pvtest::movingCenterLines()) < 0.01);
        std::vector<int> cuts[3] = {{12}, {9}, {10, 19}};
        requireSameAsWhole(whole, extractParts(v, WChoice::parse("b"), fs, cuts));
    }
}

TEST_CASE("joinPieces joins at shared ends, closes loops, and leaves the rest", "[extract][part]") {
    auto line = [](std::vector<double> xs, bool closed = false) {
        PolyLine l;
        for (double x : xs) {
            l.points.push_back({x, 0, 0});
            l.cls.push_back(1);
            l.swirl.push_back(float(x));
            l.residual.push_back(0);
        }
        l.closed = closed;
        return l;
    };
    // 0-1-2 and 4-3-2 meet at 2; 5-6, 6-7 and 7-5 form a loop; 9 stands alone; 10-11-12 is closed already.
    auto joined = joinPieces({line({0, 1, 2}), line({5, 6}), line({4, 3, 2}), line({9}), line({6, 7}), line({7, 5}),
                              line({10, 11, 12}, true)});
    REQUIRE(joined.size() == 4);
    CHECK(joined[0].points.size() == 5);
    CHECK(joined[0].points[4][0] == 4);
    CHECK(!joined[0].closed);
    CHECK(joined[1].closed);
    CHECK(joined[1].points.size() == 3);
    CHECK(joined[1].points[0][0] == 5);
    CHECK(joined[2].points.size() == 1);
    CHECK(joined[3].closed);

    std::vector<PolyLine> ls = {line({1, 0.2, 3, 4, 0.1, 5}), line({2, 3, 0.5, 4}, true), line({6, 7}, true)};
    keepSwirling(ls, 1.0);
    REQUIRE(ls.size() == 5);
    CHECK(ls[0].points.size() == 1);
    CHECK(ls[1].points.size() == 2);
    CHECK(ls[2].points.size() == 1);
    CHECK(ls[3].points.size() == 3);  // the loop 2 3 (0.5) 4, opened at 0.5: 4 2 3
    CHECK(ls[3].points[0][0] == 4);
    CHECK(!ls[3].closed);
    CHECK(ls[4].closed);
}
