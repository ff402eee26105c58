// The converter's property, case by case: a random analytic field through convert, info, extract and render, each
// result compared with the same command on the dense input. Used by the suite's short run and `./run proptest`.
#pragma once
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cli/command_line.h"
#include "cli/file_roles.h"
#include "converter/field_io.h"
#include "core/error.h"
#include "core/generators.h"
#include "process_run.h"
#include "render/png_write.h"

namespace pvprop {

// pvcast's command line run in this process, as main runs it (parse, the file-role checks, the command) with its
// stdout discarded: the CLI's own code path, without a process per command. Returns "" or the error line.
inline std::string runCli(const std::string& line) {
    std::istringstream in("pvcast " + line);
    std::vector<std::string> words;
    for (std::string w; in >> w;) words.push_back(w);
    std::vector<const char*> argv;
    for (const std::string& w : words) argv.push_back(w.c_str());
    std::fflush(stdout);
    const int saved = ::dup(1), null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    std::string error;
    try {
        pv::CommandLine cli;
        const pv::Command c = cli.parse(int(argv.size()), argv.data());
        pv::checkFileRoles(c);
        if (pv::runCommand(c) != 0) error = "exit status non-zero";
    } catch (const CLI::ParseError& e) {
        error = std::string("parse: ") + e.what();
    } catch (const std::exception& e) {
        error = e.what();
    }
    std::fflush(stdout);
    ::dup2(saved, 1);
    ::close(saved);
    ::close(null);
    return error;
}

// One point of an extracted line as the legacy file holds it: position, class, swirling strength, residual.
struct Point {
    float x, y, z;
    int cls;
    float swirl, residual;
    auto key() const { return std::make_tuple(x, y, z, cls, swirl, residual); }
    bool operator<(const Point& o) const { return key() < o.key(); }
    bool operator==(const Point& o) const { return key() == o.key(); }
};
using Line = std::vector<Point>;

// A line in a form that ignores where it starts and which way it runs: an open line runs from its smaller end, a
// closed one (its repeated first point dropped) from its smallest point, towards its smaller neighbour.
inline Line canonical(Line l, bool closed) {
    if (closed && l.size() > 1) {
        l.pop_back();
        Line best;
        for (int dir = 0; dir < 2; ++dir) {
            for (std::size_t s = 0; s < l.size(); ++s) {
                Line r(l.begin() + std::ptrdiff_t(s), l.end());
                r.insert(r.end(), l.begin(), l.begin() + std::ptrdiff_t(s));
                if (best.empty() || r < best) best = r;
            }
            std::reverse(l.begin(), l.end());
        }
        return best;
    }
    Line r(l.rbegin(), l.rend());
    return r < l ? r : l;
}

// The lines of a legacy VTK polydata file as pvcast extract writes it (core/vtk_write.h), each canonical, sorted.
inline std::vector<Line> readVtkLines(const std::string& path) {
    std::ifstream f(path);
    std::string word;
    std::vector<Point> pts;
    std::vector<std::vector<std::size_t>> cells;
    std::size_t n = 0;
    while (f >> word) {
        if (word == "POINTS") {
            f >> n >> word;
            pts.resize(n);
            for (Point& p : pts) f >> p.x >> p.y >> p.z;
        } else if (word == "VERTICES" || word == "LINES") {
            std::size_t count, size;
            f >> count >> size;
            for (std::size_t c = 0; c < count; ++c) {
                std::size_t k;
                f >> k;
                std::vector<std::size_t> ids(k);
                for (std::size_t& i : ids) f >> i;
                cells.push_back(ids);
            }
        } else if (word == "SCALARS") {
            std::string name, type, lut, deflt;
            int comps;
            f >> name >> type >> comps >> lut >> deflt;
            for (Point& p : pts) {
                if (name == "class") f >> p.cls;
                else if (name == "swirling_strength") f >> p.swirl;
                else f >> p.residual;
            }
        }
    }
    if (!f.eof()) throw pv::Error("'" + path + "' does not parse as pvcast's legacy VTK lines");
    std::vector<Line> lines;
    for (const auto& ids : cells) {
        Line l;
        for (std::size_t i : ids) l.push_back(pts.at(i));
        lines.push_back(canonical(l, ids.size() > 2 && ids.front() == ids.back()));
    }
    std::sort(lines.begin(), lines.end());
    return lines;
}

// What one case is: a field, its lattice, w and the converter's options, all drawn from one seed.
struct Case {
    std::uint64_t seed;
    std::string field;  // "helix" or a generator's name
    pv::Lattice lattice;
    double scale = 1;   // v is multiplied by it (the lines must not change)
    double helixAmplitude = 0.3, helixFrequency = 1.5;
    std::string w;      // "a", "b" or "file" (a second analytic field)
    std::string wField;
    std::string radius;    // "" (the default) or a number
    std::string strength;  // "" (the default) or a number
    std::string describe() const {
        std::ostringstream s;
        s << "case seed " << seed << ": " << field << " " << lattice.dims[0] << "x" << lattice.dims[1] << "x"
          << lattice.dims[2] << " origin (" << lattice.origin[0] << ", " << lattice.origin[1] << ", " << lattice.origin[2]
          << ") spacing (" << lattice.spacing[0] << ", " << lattice.spacing[1] << ", " << lattice.spacing[2]
          << ") scale " << scale << " w " << w << (w == "file" ? " (" + wField + ")" : "") << " radius '" << radius
          << "' min-strength '" << strength << "'";
        return s.str();
    }
};

// The helix of issue 21: v = (-y + A sin kz, x - A cos kz, 1); its PV lines wind about the z axis.
inline pv::Vec3d helix(const Case& c, const pv::Vec3d& x) {
    const double k = c.helixFrequency, a = c.helixAmplitude;
    return {-x[1] + a * std::sin(k * x[2]), x[0] - a * std::cos(k * x[2]), 1.0};
}

// Case `seed` (the same seed, the same case): most cases small, some with one axis up to 200 nodes, at most
// `maxNodes` nodes.
inline Case drawCase(std::uint64_t seed, double maxNodes) {
    std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull);
    auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    auto integer = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
    static const char* const fields[] = {"helix", "stuart", "moving-center", "tornado", "abc", "borromean"};
    Case c;
    c.seed = seed;
    c.field = fields[integer(0, 5)];
    pv::Vec3d lo{-2, -2, 0}, hi{2, 2, 4 * M_PI / 3};
    if (c.field != "helix") {
        const pv::GeneratorInfo* g = pv::findGenerator(c.field);
        lo = g->lo;
        hi = g->hi;
    }
    c.helixAmplitude = uniform(0.1, 0.5);
    c.helixFrequency = uniform(0.5, 3);
    do {
        const bool large = uniform(0, 1) < 0.15;
        const int big = integer(0, 2);
        for (int a = 0; a < 3; ++a) c.lattice.dims[a] = large && a == big ? integer(33, 200) : integer(9, large ? 40 : 24);
    } while (double(c.lattice.nodeCount()) > maxNodes);
    // A box about a random centre of the domain, 30% to 130% of its extent per axis.
    for (int a = 0; a < 3; ++a) {
        const double extent = (hi[a] - lo[a]) * uniform(0.3, 1.3), centre = lo[a] + (hi[a] - lo[a]) * uniform(0.2, 0.8);
        c.lattice.spacing[a] = extent / (c.lattice.dims[a] - 1);
        c.lattice.origin[a] = centre - extent / 2;
    }
    c.scale = std::pow(10.0, uniform(-2, 2));
    const int w = integer(0, 2);
    c.w = w == 0 ? "a" : w == 1 ? "b" : "file";
    c.wField = fields[integer(1, 5)];
    if (uniform(0, 1) < 0.7) {
        const double h = std::min({c.lattice.spacing[0], c.lattice.spacing[1], c.lattice.spacing[2]});
        c.radius = std::to_string(h * uniform(0.3, 3));
    }
    const double s = uniform(0, 1);
    c.strength = s < 0.3 ? "" : s < 0.5 ? "0" : std::to_string(uniform(0.01, 0.6));
    return c;
}

inline pv::Grid sample(const Case& c, const std::string& field, double scale) {
    pv::Grid g(c.lattice, 3);
    for (int k = 0; k < c.lattice.dims[2]; ++k)
        for (int j = 0; j < c.lattice.dims[1]; ++j)
            for (int i = 0; i < c.lattice.dims[0]; ++i) {
                const pv::Vec3d x = c.lattice.world(i, j, k);
                const pv::Vec3d v = field == "helix" ? helix(c, x) : pv::evaluate(field, x);
                for (int a = 0; a < 3; ++a) g.at(i, j, k)[a] = float(scale * v[a]);
            }
    return g;
}

// What a case showed, for the run's summary: the commands it ran failed (error names the first) or agreed.
struct Outcome {
    std::string error;     // "" when every command succeeded and every comparison held
    std::size_t lines = 0; // polylines the dense extraction found
    bool drawn = false;    // the dense image shows a line
};

// Runs one case in `s`: convert, info, extract and render of the container, extract and render of the dense input.
inline Outcome runCase(const pvtest::Scratch& s, const Case& c) {
    Outcome out;
    const std::string field = s / "field.nrrd", wfile = s / "w.nrrd", pvb = s / "c.pvb";
    pv::writeNrrd(field, sample(c, c.field, c.scale));
    std::string wOpt = " --w " + c.w;
    if (c.w == "file") {
        pv::writeNrrd(wfile, sample(c, c.wField, 1.0));
        wOpt = " --w " + wfile;
    }
    const std::string radius = c.radius.empty() ? "" : " --radius " + c.radius;
    const std::string strength = c.strength.empty() ? "" : " --min-strength " + c.strength;
    auto step = [&](const std::string& what, const std::string& line) {
        if (!out.error.empty()) return;
        const std::string e = runCli(line);
        if (!e.empty()) out.error = what + " (pvcast " + line + "): " + e;
    };
    step("convert", "convert " + field + wOpt + radius + strength + " -q -o " + pvb);
    step("info", "info " + pvb);
    step("extract of the container", "extract " + pvb + " -q -o " + (s / "c.vtk"));
    step("extract of the dense input", "extract " + field + wOpt + strength + " -q -o " + (s / "d.vtk"));
    const std::string image = " --backend cpu --width 48 --height 36 -q -o ";
    step("render of the container", "render " + pvb + image + (s / "c.png"));
    step("render of the dense input", "render " + field + wOpt + radius + strength + image + (s / "d.png"));
    if (!out.error.empty()) return out;
    const std::vector<Line> cl = readVtkLines(s / "c.vtk"), dl = readVtkLines(s / "d.vtk");
    out.lines = dl.size();
    if (cl != dl) {
        out.error = "the container's " + std::to_string(cl.size()) + " lines are not the dense input's " +
                    std::to_string(dl.size());
        return out;
    }
    int w = 0, h = 0;
    const std::vector<std::uint8_t> ci = pv::readPng(s / "c.png", w, h), di = pv::readPng(s / "d.png", w, h);
    for (std::size_t p = 0; p + 3 < di.size(); p += 4) out.drawn = out.drawn || di[p] != di[0] || di[p + 1] != di[1] || di[p + 2] != di[2];
    if (ci != di) out.error = "the container's image is not the dense input's";
    return out;
}

}  // namespace pvprop
