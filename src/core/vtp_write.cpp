// Extracted lines as VTK XML PolyData (.vtp): the legacy writer's points, cells and point arrays, raw appended.
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "core/vtk_write.h"
#include "core/vtk_xml.h"

namespace pv {

namespace {

// A cell array as VTK XML stores it: point ids back to back, and each cell's end in them.
struct Cells {
    std::vector<std::int64_t> connectivity, offsets;
    void end() { offsets.push_back(std::int64_t(connectivity.size())); }
};

std::string cellTags(VtkXmlAppended& x, const char* tag, const Cells& c) {
    if (c.offsets.empty()) return "";
    return std::string("<") + tag + ">\n" + x.array("Int64", "connectivity", 1, c.connectivity) +
           x.array("Int64", "offsets", 1, c.offsets) + "</" + tag + ">\n";
}

}  // namespace

void writeVtpLines(const std::string& path, const ExtractResult& r) {
    std::vector<float> points;
    std::vector<std::int32_t> cls;
    std::vector<float> swirl, residual;
    std::vector<std::int32_t> track;  // as the legacy file: a point array, written only when the lines carry tracks
    bool tracked = false;
    for (const PolyLine& l : r.lines) tracked = tracked || l.track >= 0;
    Cells verts, lines;
    for (const PolyLine& l : r.lines) {
        const std::size_t n = l.points.size();
        if (l.cls.size() != n || l.swirl.size() != n || l.residual.size() != n)
            throw Error("writeVtpLines: a line's point data does not match its points");
        const std::int64_t base = std::int64_t(cls.size());
        for (std::size_t i = 0; i < n; ++i) {
            for (int a = 0; a < 3; ++a) points.push_back(float(l.points[i][a]));
            cls.push_back(std::int32_t(l.cls[i]));
            swirl.push_back(l.swirl[i]);
            residual.push_back(l.residual[i]);
            if (tracked) track.push_back(std::int32_t(l.track));
        }
        // As in the legacy file: one point is a vertex, a closed line repeats its first point's id.
        Cells& c = n == 1 ? verts : lines;
        if (n == 0) continue;
        for (std::size_t i = 0; i < n; ++i) c.connectivity.push_back(base + std::int64_t(i));
        if (n > 1 && l.closed) c.connectivity.push_back(base);
        c.end();
    }
    VtkXmlAppended x;
    std::string body = "<PolyData>\n<Piece NumberOfPoints=\"" + std::to_string(cls.size()) + "\" NumberOfVerts=\"" +
                       std::to_string(verts.offsets.size()) + "\" NumberOfLines=\"" + std::to_string(lines.offsets.size()) +
                       "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
    body += "<PointData Scalars=\"class\">\n" + x.array("Int32", "class", 1, cls) +
            x.array("Float32", "swirling_strength", 1, swirl) + x.array("Float32", "residual", 1, residual) +
            (tracked ? x.array("Int32", "track_id", 1, track) : std::string()) + "</PointData>\n";
    body += "<Points>\n" + x.array("Float32", "Points", 3, points) + "</Points>\n";
    body += cellTags(x, "Verts", verts) + cellTags(x, "Lines", lines);
    body += "</Piece>\n</PolyData>\n";
    x.write(path, "PolyData", body);
}

}  // namespace pv
