// Gerris OutputLocation parsing: header columns, lines grouped into time steps, 2D or 3D points mapped to grid nodes.
#include "converter/gerris_location.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "converter/reader_formats.h"
#include "converter/text_parse.h"
#include "converter/text_scanner.h"
#include "core/error.h"
#include "core/printable.h"
#include "core/files.h"

namespace pv {

namespace {

using text::numberText;

// The columns we read, 0-based, from the header "# 1:t 2:x 3:y 4:z 5:P 6:Pmac 7:U 8:V ..." (gerris3D adds W).
struct Columns {
    std::size_t count = 0;
    std::size_t u = 0, v = 0, w = 0;  // w = 0: no W column
    std::vector<std::string> names;
};

Columns parseHeader(const std::string& path, const std::string& line) {
    const std::string expected = "expected a Gerris OutputLocation header '# 1:t 2:x 3:y 4:z ...'";
    std::vector<std::string> w = text::words(line);
    if (w.empty() || w[0] != "#") throw Error("'" + path + "': the first line is not a header; " + expected);
    Columns c;
    static const char* const kFixed[] = {"t", "x", "y", "z"};
    for (std::size_t i = 1; i < w.size(); ++i) {
        const std::size_t colon = w[i].find(':');
        const auto number = text::parseInt(w[i].substr(0, colon == std::string::npos ? 0 : colon));
        if (colon == std::string::npos || !number || *number != (long long)i || colon + 1 == w[i].size())
            throw Error("'" + path + "': header entry '" + shown(w[i]) + "' is not '" + std::to_string(i) + ":NAME'; " + expected);
        const std::string name = w[i].substr(colon + 1);
        if (i <= 4 && text::lower(name) != kFixed[i - 1])
            throw Error("'" + path + "': header column " + std::to_string(i) + " is '" + shown(name) + "', not '" +
                        kFixed[i - 1] + "'; " + expected);
        if (i > 4 && name == "U") c.u = i - 1;
        if (i > 4 && name == "V") c.v = i - 1;
        if (i > 4 && name == "W") c.w = i - 1;
        c.names.push_back(name);
    }
    if (c.names.size() < 4) throw Error("'" + path + "': the header has " + std::to_string(c.names.size()) +
                                        " columns; " + expected);
    for (auto [col, name] : {std::pair{c.u, "U"}, std::pair{c.v, "V"}})
        if (col == 0)
            throw Error("'" + path + "': the header names no " + std::string(name) + " column (it has " +
                        text::quotedList(c.names) + "); OutputLocation must sample the velocity");
    c.count = c.names.size();
    return c;
}

// One data line's values in the columns we use.
struct Sample {
    double x, y, z;
    float u, v, w;
    std::size_t line;
};

// Splits on blanks and parses every field, so a damaged column anywhere is caught, not only in U and V.
void parseFields(const std::string& path, const std::string& s, std::size_t lineNo, const Columns& c,
                 std::vector<double>& out) {
    out.clear();
    const char* p = s.data();
    const char* end = p + s.size();
    while (true) {
        while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
        if (p == end) break;
        const char* e = p;
        while (e < end && *e != ' ' && *e != '\t' && *e != '\r') ++e;
        double x = 0;
        auto r = std::from_chars(p, e, x);
        if (r.ec != std::errc() || r.ptr != e) {
            const std::string name = out.size() < c.count ? c.names[out.size()] : "past the header's columns";
            throw Error("'" + path + "': line " + std::to_string(lineNo) + ": field " + std::to_string(out.size() + 1) +
                        " (" + shown(name) + ") '" + shown(std::string(p, e)) + "' is not a number");
        }
        out.push_back(x);
        p = e;
    }
    if (out.size() != c.count)
        throw Error("'" + path + "': line " + std::to_string(lineNo) + " has " + std::to_string(out.size()) +
                    " fields; the header names " + std::to_string(c.count));
    for (std::size_t col : {std::size_t(0), std::size_t(1), std::size_t(2), std::size_t(3), c.u, c.v, c.w})
        if (!std::isfinite(out[col]))
            throw Error("'" + path + "': line " + std::to_string(lineNo) + ": " + c.names[col] + " is " +
                        numberText(out[col]) + "; the simulation diverged or the file is damaged");
}

// A regular axis through sorted, distinct coordinates: the smallest gap is the spacing (a gap spanning several
// nodes is a column lost to the solid), and every coordinate must then sit on a node.
void fitAxis(const std::string& path, std::vector<double> c, const char* axis, int& n, double& origin, double& spacing) {
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    if (c.size() < 2)
        throw Error("'" + path + "': the points of the first step span a single " + axis +
                    "; a 2D grid needs at least 2 nodes per axis");
    double gap = c[1] - c[0];
    for (std::size_t i = 2; i < c.size(); ++i) gap = std::min(gap, c[i] - c[i - 1]);
    const double range = c.back() - c.front();
    const double steps = std::round(range / gap);
    if (steps > 1e6)
        throw Error("'" + path + "': the " + axis + " coordinates are too unevenly spaced for a regular grid; give "
                    "--dims, --origin and --spacing");
    n = int(steps) + 1;
    origin = c.front();
    spacing = range / steps;
    for (double x : c)
        if (std::abs((x - origin) / spacing - std::round((x - origin) / spacing)) > 0.1)
            throw Error("'" + path + "': " + axis + " = " + numberText(x) + " is not on a regular grid of spacing " +
                        numberText(spacing) + " from " + numberText(origin) + "; give --dims, --origin and --spacing");
}

std::string pointText(const Sample& s, bool is3D) {
    return "(" + numberText(s.x) + ", " + numberText(s.y) + (is3D ? ", " + numberText(s.z) : std::string()) + ")";
}

std::string vecText(const Vec3d& v, bool is3D) {
    return "(" + numberText(v[0]) + ", " + numberText(v[1]) + (is3D ? ", " + numberText(v[2]) : std::string()) + ")";
}

class Parser {
public:
    Parser(const std::string& path, const ReaderOptions& opts) : path_(path), opts_(opts) {}
    GerrisLocation run();

private:
    void finishStep();                 // maps the samples of the current step onto the grid
    void setLattice();                 // from opts, or fitted to the first step's points
    bool is3D() const { return out_.components == 3; }
    void checkGridSize() const;        // the points must cover the grid, and a step must fit in memory
    void checkStepMemory(std::size_t steps) const;
    std::size_t nodeOf(const Sample& s) const;
    std::string where(std::size_t line) const { return "'" + path_ + "': line " + std::to_string(line); }

    std::string path_;
    ReaderOptions opts_;
    GerrisLocation out_;
    std::vector<Sample> step_;
    double t_ = 0;
    std::vector<char> present0_;       // which nodes the first step has
    std::size_t count0_ = 0;
    std::vector<char> seen_;
    bool hasW_ = false;
};

GerrisLocation Parser::run() {
    const SharedFile file = openShared(path_);  // a regular file only: a FIFO or a device is refused, not read
    TextScanner in(file, 0, file->size());
    std::string line;
    if (!in.line(line))
        throw Error("'" + path_ + "': empty file; expected a Gerris OutputLocation header '# 1:t 2:x 3:y 4:z ...'");
    const Columns cols = parseHeader(path_, line);
    hasW_ = cols.w != 0;
    for (std::size_t i = 0; i < cols.names.size(); ++i) out_.header += (i ? " " : "") + cols.names[i];
    std::vector<double> f;
    std::size_t lineNo = 1;
    while (in.line(line)) {
        ++lineNo;
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        // Gerris writes the header again when a run restarts into the same file.
        if (line[0] == '#') {
            parseHeader(path_, line);
            continue;
        }
        parseFields(path_, line, lineNo, cols, f);
        const double t = f[0];
        if (step_.empty() || t != t_) {
            if (!step_.empty()) {
                if (t < t_)
                    throw Error(where(lineNo) + ": time " + numberText(t) + " comes after " + numberText(t_) +
                                "; the steps must be in increasing time");
                finishStep();
            }
            t_ = t;
        }
        step_.push_back({f[1], f[2], f[3], float(f[cols.u]), float(f[cols.v]), hasW_ ? float(f[cols.w]) : 0.f, lineNo});
    }
    if (step_.empty() && out_.times.empty()) throw Error("'" + path_ + "': no data lines after the header");
    finishStep();
    return std::move(out_);
}

void Parser::setLattice() {
    Lattice& l = out_.lattice;
    if (opts_.haveDims) {
        if (opts_.dims[2] != 1 && !hasW_)
            throw Error("'" + path_ + "': --dims " + text::dimsText(opts_.dims) + " is 3D but the file has no W column; "
                        "2D Gerris points take --dims NX NY 1");
        l = {opts_.dims, opts_.origin, opts_.spacing};
        out_.components = opts_.dims[2] == 1 ? 2 : 3;
        if (!is3D()) {
            l.origin[2] = 0;
            l.spacing[2] = 1;
        }
        checkLattice(path_, l, is3D() ? 3 : 2, is3D() ? Shape::Volume : Shape::Frame);
        checkGridSize();
        return;
    }
    std::vector<double> xs, ys, zs;
    for (const Sample& s : step_) xs.push_back(s.x), ys.push_back(s.y), zs.push_back(s.z);
    std::sort(zs.begin(), zs.end());
    out_.components = hasW_ && zs.front() != zs.back() ? 3 : 2;
    fitAxis(path_, xs, "x", l.dims[0], l.origin[0], l.spacing[0]);
    fitAxis(path_, ys, "y", l.dims[1], l.origin[1], l.spacing[1]);
    if (is3D()) {
        fitAxis(path_, zs, "z", l.dims[2], l.origin[2], l.spacing[2]);
    } else {
        l.dims[2] = 1;
        l.origin[2] = 0;
        l.spacing[2] = 1;
    }
    checkGridSize();
}

// Before anything is allocated per node: a solid may hide some of the grid's points, never most of them, so a few
// lines cannot imply a huge lattice; and each step's (u, v) must fit the memory this machine has.
void Parser::checkGridSize() const {
    const Lattice& l = out_.lattice;
    const double nodes = double(l.dims[0]) * double(l.dims[1]) * double(l.dims[2]);
    if (nodes > 8 * double(step_.size()))
        throw Error("'" + path_ + "': the first step's " + std::to_string(step_.size()) + " points are too few for the " +
                    (is3D() ? text::dimsText(l.dims) : std::to_string(l.dims[0]) + "x" + std::to_string(l.dims[1])) + " grid " +
                    (opts_.haveDims ? "of --dims" : "they span") + " (" + numberText(nodes) +
                    " nodes); a solid can hide some points, not most: give --dims, --origin and --spacing of the "
                    "sampled grid");
    checkStepMemory(1);
}

void Parser::checkStepMemory(std::size_t steps) const {
    const Dims& d = out_.lattice.dims;
    const double bytes = double(steps) * double(d[0]) * double(d[1]) * double(d[2]) * out_.components * sizeof(float);
    const double avail = double(availableMemoryBytes());
    if (bytes > avail)
        throw Error("'" + path_ + "': " + std::to_string(steps) + " steps on a grid of " + text::dimsText(out_.lattice.dims) +
                    " need " + numberText(std::round(bytes / double(1 << 20))) + " MiB, more than the " +
                    numberText(std::round(avail / double(1 << 20))) + " MiB this machine has available; refusing");
}

std::size_t Parser::nodeOf(const Sample& s) const {
    const Lattice& l = out_.lattice;
    const double f[3] = {(s.x - l.origin[0]) / l.spacing[0], (s.y - l.origin[1]) / l.spacing[1],
                         is3D() ? (s.z - l.origin[2]) / l.spacing[2] : 0.0};
    std::size_t index = 0;
    for (int a = 2; a >= 0; --a) {
        const double i = std::round(f[a]);
        // A quarter cell: far more than %g's rounding, far less than a neighbour's distance.
        if (std::abs(f[a] - i) > 0.25 || i < 0 || i >= l.dims[a])
            throw Error(where(s.line) + ": point " + pointText(s, is3D()) + " is not a node of the grid (dims " +
                        text::dimsText(l.dims) + ", origin " + vecText(l.origin, is3D()) + ", spacing " +
                        vecText(l.spacing, is3D()) + ")");
        index = index * std::size_t(l.dims[a]) + std::size_t(i);
    }
    return index;
}

void Parser::finishStep() {
    const bool first = out_.times.empty();
    if (first) setLattice();
    const Lattice& l = out_.lattice;
    const std::size_t nodes = l.nodeCount();
    const std::size_t c = std::size_t(out_.components);
    if (!first && step_.size() != count0_)
        throw Error("'" + path_ + "': ragged steps: t = " + numberText(t_) + " has " + std::to_string(step_.size()) +
                    " points (ending at line " + std::to_string(step_.back().line) + ") but t = " +
                    numberText(out_.times[0]) + " has " + std::to_string(count0_));
    if (!first) checkStepMemory(out_.times.size() + 1);
    seen_.assign(nodes, 0);
    const std::size_t base = out_.values.size();
    out_.values.resize(base + c * nodes, 0.f);  // zero: the no-slip velocity of the solid's skipped points
    for (const Sample& s : step_) {
        const std::size_t n = nodeOf(s);
        if (seen_[n])
            throw Error(where(s.line) + ": point " + pointText(s, is3D()) + " appears twice in the step at t = " +
                        numberText(t_));
        if (!first && !present0_[n])
            throw Error(where(s.line) + ": point " + pointText(s, is3D()) + " is in the step at t = " + numberText(t_) +
                        " but missing from the step at t = " + numberText(out_.times[0]));
        seen_[n] = 1;
        out_.values[base + c * n] = s.u;
        out_.values[base + c * n + 1] = s.v;
        if (is3D()) out_.values[base + c * n + 2] = s.w;
    }
    if (first) {
        // Gerris skips points inside the solid; a missing point on the border means points were lost instead
        // (Gerris drops points exactly on the top or right boundary, which is why grids are cell-centred).
        for (int k = 0; k < l.dims[2]; ++k)
            for (int j = 0; j < l.dims[1]; ++j)
                for (int i = 0; i < l.dims[0]; ++i) {
                    if (seen_[l.index(i, j, k)]) continue;
                    const bool border = i == 0 || j == 0 || i == l.dims[0] - 1 || j == l.dims[1] - 1 ||
                                        (is3D() && (k == 0 || k == l.dims[2] - 1));
                    if (border) {
                        const Sample p{l.origin[0] + i * l.spacing[0], l.origin[1] + j * l.spacing[1],
                                       l.origin[2] + k * l.spacing[2], 0.f, 0.f, 0.f, 0};
                        throw Error("'" + path_ + "': the step at t = " + numberText(t_) + " lacks the border point " +
                                    pointText(p, is3D()) + "; only points inside a solid may be missing");
                    }
                }
        present0_ = seen_;
        count0_ = step_.size();
        out_.filled = nodes - count0_;
        out_.fluid.assign(seen_.begin(), seen_.end());
    }
    out_.times.push_back(t_);
    step_.clear();
}

}  // namespace

bool looksLikeGerrisLocation(const std::string& firstBytes) {
    return text::lower(firstBytes).rfind("# 1:t 2:x 3:y 4:z", 0) == 0;
}

GerrisLocation readGerrisLocation(const std::string& path, const ReaderOptions& opts) {
    return Parser(path, opts).run();
}

}  // namespace pv
