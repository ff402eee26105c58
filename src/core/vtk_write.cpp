// Formats extracted lines as legacy VTK ASCII polydata and writes them through writeFileAtomically; picks the writer.
#include "core/vtk_write.h"

#include <cstdio>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/output_formats.h"

namespace pv {

namespace {

// %.9g round-trips a float exactly; the lines are stored in double, VTK reads them as float.
void appendf(std::string& s, const char* fmt, double x) {
    char buf[48];
    int n = std::snprintf(buf, sizeof buf, fmt, x);
    s.append(buf, std::size_t(n));
}

void appendInt(std::string& s, long long x) { s += std::to_string(x); }

}  // namespace

void writeLines(const std::string& path, const ExtractResult& result) {
    if (outputFormat("extract", path) == OutputFormat::VtkPolyData) writeVtpLines(path, result);
    else writeVtkLines(path, result);
}

void writeVtkLines(const std::string& path, const ExtractResult& r) {
    std::size_t nPoints = 0, nLines = 0, lineSize = 0, nVerts = 0;
    for (const PolyLine& l : r.lines) {
        std::size_t n = l.points.size();
        if (l.cls.size() != n || l.swirl.size() != n || l.residual.size() != n)
            throw Error("writeVtkLines: a line's point data does not match its points");
        nPoints += n;
        if (n >= 2) {
            ++nLines;
            lineSize += 1 + n + (l.closed ? 1 : 0);
        } else if (n == 1) {
            ++nVerts;
        }
    }

    std::string s;
    s.reserve(64 + nPoints * 64);
    s += "# vtk DataFile Version 3.0\npvcast parallel-vectors lines\nASCII\nDATASET POLYDATA\n";
    s += "POINTS " + std::to_string(nPoints) + " float\n";
    for (const PolyLine& l : r.lines)
        for (const Vec3d& p : l.points) {
            appendf(s, "%.9g ", float(p[0]));
            appendf(s, "%.9g ", float(p[1]));
            appendf(s, "%.9g\n", float(p[2]));
        }
    if (nVerts > 0) {
        s += "VERTICES " + std::to_string(nVerts) + " " + std::to_string(2 * nVerts) + "\n";
        std::size_t base = 0;
        for (const PolyLine& l : r.lines) {
            if (l.points.size() == 1) s += "1 " + std::to_string(base) + "\n";
            base += l.points.size();
        }
    }
    if (nLines > 0) {
        s += "LINES " + std::to_string(nLines) + " " + std::to_string(lineSize) + "\n";
        std::size_t base = 0;
        for (const PolyLine& l : r.lines) {
            std::size_t n = l.points.size();
            if (n >= 2) {
                appendInt(s, (long long)(n + (l.closed ? 1 : 0)));
                for (std::size_t i = 0; i < n; ++i) { s += ' '; appendInt(s, (long long)(base + i)); }
                if (l.closed) { s += ' '; appendInt(s, (long long)base); }
                s += '\n';
            }
            base += n;
        }
    }
    if (nPoints > 0) {
        s += "POINT_DATA " + std::to_string(nPoints) + "\n";
        s += "SCALARS class int 1\nLOOKUP_TABLE default\n";
        for (const PolyLine& l : r.lines)
            for (int c : l.cls) { appendInt(s, c); s += '\n'; }
        s += "SCALARS swirling_strength float 1\nLOOKUP_TABLE default\n";
        for (const PolyLine& l : r.lines)
            for (float x : l.swirl) appendf(s, "%.9g\n", x);
        s += "SCALARS residual float 1\nLOOKUP_TABLE default\n";
        for (const PolyLine& l : r.lines)
            for (float x : l.residual) appendf(s, "%.9g\n", x);
        bool tracked = false;
        for (const PolyLine& l : r.lines) tracked = tracked || l.track >= 0;
        if (tracked) {
            s += "SCALARS track_id int 1\nLOOKUP_TABLE default\n";
            for (const PolyLine& l : r.lines)
                for (std::size_t i = 0; i < l.points.size(); ++i) { appendInt(s, l.track); s += '\n'; }
        }
    }
    writeFileAtomically(path, s);
}

}  // namespace pv
