// The library's extraction calls (container/extract_lines.h): their checks and words, the strength criterion on
// parts and containers, and the distributed join PVLines runs over MPI, simulated here rank by rank.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <tuple>
#include <unistd.h>

#include "container/box_fields.h"
#include "container/extract_lines.h"
#include "container/sparse_source.h"
#include "container/strength.h"
#include "converter/convert.h"
#include "converter/generator_reader.h"
#include "core/error.h"
#include "core/field_part.h"
#include "core/generators.h"
#include "core/lattice_check.h"
#include "core/line_pieces.h"
#include "core/line_stats.h"
#include "test_util.h"

using namespace pv;

namespace {

using Point = std::tuple<double, double, double>;
using Canon = std::vector<std::tuple<Point, int, float, float>>;

// A line in one direction and, for a loop, from its smallest point: equal lines compare equal.
Canon canonical(const PolyLine& l) {
    Canon s;
    for (std::size_t i = 0; i < l.points.size(); ++i)
        s.emplace_back(Point{l.points[i][0], l.points[i][1], l.points[i][2]}, l.cls[i], l.swirl[i], l.residual[i]);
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

std::multiset<std::pair<bool, Canon>> lineSet(const std::vector<PolyLine>& ls) {
    std::multiset<std::pair<bool, Canon>> s;
    for (const auto& l : ls) s.insert({l.closed, canonical(l)});
    return s;
}

// The part owning cell layers [c0, c1) of v's lattice (all of x and y), its fields on kLineMargin cells more, with
// the whole lattice's scales: what one PVLines rank extracts from.
struct Rank {
    ExtractPart part;
    bool hasCells = false;
    std::vector<PolyLine> pieces;
};
Rank extractRank(const Grid& v, const WChoice& w, const FieldSet& whole, int c0, int c1, const LineOptions& o) {
    const Lattice& L = v.lattice;
    Rank r;
    r.part.whole = L;
    r.part.ownedLo = {0, 0, c0};
    r.part.ownedHi = {L.dims[0] - 1, L.dims[1] - 1, c1};
    r.hasCells = c1 > c0;
    if (!r.hasCells) return r;
    NodeBox box{{0, 0, std::max(0, c0 - kLineMargin)}, {L.dims[0], L.dims[1], 0}};
    box.size[2] = std::min(L.dims[2] - 1, c1 + kLineMargin) - box.lo[2] + 1;
    r.part.offset = box.lo;
    FieldSet fs = derivePart(L, v.data.data(), NodeBox{{0, 0, 0}, L.dims}, box, w.kind, nullptr, false, whole.vUnit);
    fs.fScale = whole.fScale;
    fs.vScale = whole.vScale;
    r.pieces = extractFieldLines(fs, o, r.part).lines;
    return r;
}

// What pvcastJoinAcrossRanks does over MPI, with the messages replaced by reads of the other ranks' pieces: each
// rank offers the pieces that reach its part's border, all plan from the same ends, each joined line is assembled
// by its owner, then min swirl cuts the whole lines. Checks that each line lives on the rank holding its first
// piece, whose first point that rank owns.
std::vector<std::vector<PolyLine>> joinRanks(std::vector<Rank>& ranks, const LineOptions& o) {
    std::vector<std::vector<std::size_t>> offered(ranks.size());
    std::vector<std::vector<PieceEnds>> ends(ranks.size());
    for (std::size_t r = 0; r < ranks.size(); ++r)
        for (std::size_t i = 0; ranks[r].hasCells && i < ranks[r].pieces.size(); ++i)
            if (reachesPartBorder(ranks[r].pieces[i], ranks[r].part)) {
                offered[r].push_back(i);
                ends[r].push_back(endsOf(ranks[r].pieces[i]));
            }
    const DistributedJoin plan = planDistributedJoin(ends);
    auto piece = [&](std::size_t p) -> const PolyLine& {
        const int r = plan.rankOf(p);
        return ranks[std::size_t(r)].pieces[offered[std::size_t(r)][p - plan.rankOffset[std::size_t(r)]]];
    };
    std::vector<std::vector<PolyLine>> out(ranks.size());
    for (std::size_t r = 0; r < ranks.size(); ++r) {
        std::set<std::size_t> mine(offered[r].begin(), offered[r].end());
        for (std::size_t i = 0; i < ranks[r].pieces.size(); ++i)
            if (!mine.count(i)) out[r].push_back(ranks[r].pieces[i]);
    }
    for (std::size_t j = 0; j < plan.lines.size(); ++j) {
        const int owner = plan.owner[j];
        CHECK(owner == plan.rankOf(plan.lines[j].steps.front().piece));
        out[std::size_t(owner)].push_back(assemble(plan.lines[j], piece));
    }
    for (std::size_t r = 0; r < ranks.size(); ++r) {
        const Lattice& L = ranks[r].part.whole;
        // Its first point lies in the rank's cells, or within a merged root's reach (0.05 voxel) of them.
        for (const PolyLine& l : out[r]) {
            const double z = (l.points.front()[2] - L.origin[2]) / L.spacing[2];
            CHECK(z >= ranks[r].part.ownedLo[2] - 0.05);
            CHECK(z <= ranks[r].part.ownedHi[2] + 0.05);
        }
        keepSwirling(out[r], o.minSwirl);  // cuts whole lines, where they live
    }
    return out;
}

}  // namespace

TEST_CASE("the line options and lattices the CLI refuses are refused with its words", "[extract][lines]") {
    const Lattice ok{{8, 8, 8}, {0, 0, 0}, {1, 1, 1}};
    auto refuses = [&](Lattice L, LineOptions o, const std::string& words) {
        CHECK_THROWS_WITH(checkLineInput(L, o), words);
    };
    LineOptions o;
    CHECK_NOTHROW(checkLineInput(ok, o));
    o.tolerance = 1e-7;  // float32's resolution is honoured
    CHECK_NOTHROW(checkLineInput(ok, o));
    o.tolerance = 5e-8;
    refuses(ok, o, "--tolerance 5e-08 is below 1e-07, float32's resolution (v x w is evaluated in float32, so smaller "
                   "residuals are rounding): use 1e-07 or more");
    o.tolerance = 0;
    refuses(ok, o, "--tolerance must be positive and finite, got 0");
    o.tolerance = std::numeric_limits<double>::quiet_NaN();
    refuses(ok, o, "--tolerance must be positive and finite, got nan");
    o = {};
    o.minSwirl = std::numeric_limits<double>::quiet_NaN();
    refuses(ok, o, "--min-swirl must be a finite number >= 0");
    o.minSwirl = -1;
    refuses(ok, o, "--min-swirl must be a finite number >= 0");
    o = {};
    o.minStrength = std::numeric_limits<double>::infinity();
    refuses(ok, o, "--min-strength must be a number >= 0 (0 keeps every line)");
    o = {};
    refuses({{8, 8, 1}, {0, 0, 0}, {1, 1, 1}}, o, "dims must be at least 2 in every axis, got 8 8 1");
    refuses({{1, 1, 1}, {0, 0, 0}, {1, 1, 1}}, o, "dims must be at least 2 in every axis, got 1 1 1");
    refuses({{8, 8, 8}, {0, 0, 0}, {0, 1, 1}}, o, "spacing along axis 0 is 0; it must be positive and finite");
    refuses({{8, 8, 8}, {0, 0, 0}, {1, -0.5, 1}}, o, "spacing along axis 1 is -0.5; it must be positive and finite");
    refuses({{8, 8, 8}, {0, 0, 0}, {1, 1, 1e300}}, o,
            "spacing along axis 2 is 1e+300; pvcast computes in float32, so it must lie between 1e-30 and 1e30");
    refuses({{8, 8, 8}, {0, 0, 0}, {1e-300, 1, 1}}, o,
            "spacing along axis 0 is 1e-300; pvcast computes in float32, so it must lie between 1e-30 and 1e30");
    refuses({{8, 8, 8}, {0, std::numeric_limits<double>::infinity(), 0}, {1, 1, 1}}, o, "the origin is not finite");
    // And the extraction calls check first, whatever the caller.
    FieldSet fs = deriveFields(generate("stuart", {12, 10, 10}), WChoice::parse("a"));
    o.tolerance = 1e-9;
    CHECK_THROWS_WITH(extractFieldLines(fs, o), Catch::StartsWith("--tolerance 1e-09 is below 1e-07"));
}

TEST_CASE("at the smallest tolerance the Stuart lines are still the exact three", "[extract][lines]") {
    // Below 1e-7 (5e-8) Stuart at 32^3 gained a spurious coreline: the float32 floor kMinTolerance names. At the
    // floor the lines are the three of the default tolerance, as close to the exact ones (the grid's ~0.02 voxel).
    Grid v = generate("stuart", {32, 32, 32});
    FieldSet fs = deriveFields(v, WChoice::parse("a"));
    auto farthest = [&](double tolerance) {
        LineOptions o;
        o.tolerance = tolerance;
        const ExtractResult r = extractFieldLines(fs, o);
        CHECK(r.lines.size() == 3);
        double d = 0;
        for (const auto& l : r.lines)
            for (const auto& p : l.points) d = std::max(d, pvtest::nearestLine(v.lattice, p, pvtest::stuartLines()));
        return d;
    };
    const double atDefault = farthest(LineOptions{}.tolerance), atFloor = farthest(kMinTolerance);
    CHECK(atDefault < 0.05);
    CHECK(atFloor <= atDefault + 1e-3);
}

TEST_CASE("the criterion resolves one way: asked, else the container's, else the default", "[extract][lines]") {
    CHECK(resolveMinStrength(0.3, 0.1) == 0.3);
    CHECK(resolveMinStrength(0, 0.1) == 0);
    CHECK(resolveMinStrength(-1, 0.2) == 0.2);
    CHECK(resolveMinStrength(-1, -1) == kDefaultMinStrength);
    CHECK(strengthNote(0.05, 0.1) == "--min-strength 0.05 is below the container's 0.1; its mask holds no weaker lines");
    CHECK(strengthNote(0.1, 0.1).empty());
    CHECK(strengthNote(-1, 0.1).empty());
}

TEST_CASE("pieces extracted rank by rank with the strength criterion join into the serial lines", "[extract][lines]") {
    // Borromean rings (many weak lines the criterion removes) and ABC, w = a and b, S = 0 .. 0.3, min swirl on and
    // off, over 1 to 6 z-slab ranks of a 14-cell-deep lattice and 9 ranks of a 4-cell one (more ranks than slabs).
    struct Case {
        const char* name;
        const char* w;
        Dims dims;
        int ranks;
        double minStrength, minSwirl;
    };
    for (const Case& c : {Case{"borromean", "a", {20, 18, 15}, 3, 0.1, 0}, Case{"borromean", "a", {20, 18, 15}, 6, 0.3, 0},
                          Case{"borromean", "b", {20, 18, 15}, 2, 0.1, 0.5}, Case{"abc", "a", {18, 18, 15}, 4, 0, 0},
                          Case{"abc", "a", {18, 18, 15}, 1, 0.1, 0.3}, Case{"abc", "b", {18, 18, 5}, 9, 0.1, 0}}) {
        INFO(c.name << " w = " << c.w << ", " << c.ranks << " ranks, S = " << c.minStrength << ", swirl " << c.minSwirl);
        Grid v = generate(c.name, c.dims);
        const WChoice w = WChoice::parse(c.w);
        FieldSet whole = deriveFields(v, w);
        LineOptions o;
        o.minStrength = c.minStrength;
        o.minSwirl = c.minSwirl;
        const ExtractResult serial = extractFieldLines(whole, o);
        REQUIRE(!serial.lines.empty());
        const int cells = c.dims[2] - 1;
        std::vector<Rank> ranks;
        for (int r = 0; r < c.ranks; ++r)
            ranks.push_back(extractRank(v, w, whole, cells * r / c.ranks, cells * (r + 1) / c.ranks, o));
        const auto joined = joinRanks(ranks, o);
        std::vector<PolyLine> all;
        for (const auto& r : joined) all.insert(all.end(), r.begin(), r.end());
        CHECK(lineSet(all) == lineSet(serial.lines));
    }
}

TEST_CASE("a container's lines, slab by slab and under any criterion, equal the dense extraction", "[extract][lines]") {
    namespace fs = std::filesystem;
    const fs::path out = fs::temp_directory_path() / ("pvcast-lines-" + std::to_string(::getpid()) + ".pvb");
    ConvertOptions co;
    co.w = WChoice::parse("a");
    co.minStrength = 0.1;
    convertToPvb([] { return openGenerator("borromean", {24, 22, 20}, 0.0); }, out.string(), co);
    {
        PvbFile file(out.string());
        SparseSource src(file);
        const FieldSet dense = denseFields(src);
        for (double s : {-1.0, 0.0, 0.1, 0.3}) {
            INFO("min strength " << s);
            FaceFlags faces = computeFaceFlags(dense);
            restrictToActive(faces, src);
            // The strength groups (hysteresis) are the converter's, which the mask holds; a criterion above the
            // container's is applied per cell within them.
            keepStrongFaces(faces, dense, strengthRate(resolveMinStrength(s, 0.1), dense.vScale, dense.v.lattice),
                            [&](int i, int j, int k) { return src.mask(pvk::ivec3(i, j, k)) != 0; });
            const ExtractResult whole = extractLines(dense, faces);
            for (int slab : {1, 4, 32}) {
                LineOptions o;
                o.minStrength = s;
                const ExtractResult r = extractContainerLines(file, o, 0, -1, slab);
                CHECK(r.facesKept == whole.facesKept);
                CHECK(r.facePoints == whole.facePoints);
                CHECK(lineSet(r.lines) == lineSet(whole.lines));
                CHECK(r.notes == (s == 0 ? std::vector<std::string>{strengthNote(0, 0.1)} : std::vector<std::string>{}));
            }
        }
        CHECK_THROWS_WITH(extractContainerLines(file, {}, 0, 20),
                          "extractContainerLines: cells [0, 20) are not a range of the container's 19 cell layers");
    }
    fs::remove(out);
}

TEST_CASE("a line's length and coreline share, and the summary that counts isolated points apart", "[extract][lines]") {
    PolyLine square;  // a closed unit square, two corners vortex coreline
    for (auto [x, y, c] : {std::tuple{0.0, 0.0, 1}, {1.0, 0.0, 1}, {1.0, 1.0, 0}, {0.0, 1.0, 0}}) {
        square.points.push_back({x, y, 0});
        square.cls.push_back(c);
        square.swirl.push_back(0);
        square.residual.push_back(0);
    }
    square.closed = true;
    LineMeasure m = measureLine(square);
    CHECK(m.length == 4);
    CHECK(m.coreShare == 0.5);  // one whole core side, two half ones
    square.closed = false;
    m = measureLine(square);
    CHECK(m.length == 3);
    CHECK(m.coreShare == Approx(1.5 / 3));
    PolyLine point;
    point.points = {{2, 2, 2}};
    point.cls = {1};
    point.swirl = {1};
    point.residual = {0};
    CHECK(measureLine(point).length == 0);
    CHECK(measureLine(point).coreShare == 1);
    CHECK(lineSummary({square, point, point}) ==
          "1 lines (0 vortex corelines, 1 bifurcation lines) and 2 isolated points");
}
