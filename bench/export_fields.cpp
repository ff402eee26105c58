// Writes a data set's v and w (pvcast's own derivation, normalised by powers of two: the same directions, so the
// same lines) as raw float32 for the VTK peer, and times pvcast's extraction on them.
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_common.h"
#include "container/extract_lines.h"

namespace {

using pvbench::Json;
using pvbench::num;

void writeRaw(const std::string& path, const pv::Grid& g) {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(g.data.data()), std::streamsize(g.data.size() * sizeof(float)));
    if (!f) throw std::runtime_error("cannot write " + path);
}

// The polylines as JSON, points in world coordinates with their class, so the peer script measures both
// extractions against the exact lines with one piece of code.
void writeLines(const std::string& path, const pv::ExtractResult& r) {
    Json lines = Json::array();
    for (const pv::PolyLine& l : r.lines) {
        Json line;
        line["closed"] = l.closed;
        Json& points = line["points"] = Json::array();
        for (const auto& x : l.points) points.push_back({num(x[0], "%.9g"), num(x[1], "%.9g"), num(x[2], "%.9g")});
        line["cls"] = l.cls;
        lines.push_back(line);
    }
    std::ofstream f(path);
    f << pv::jsonText(lines) << "\n";
    if (!f) throw std::runtime_error("cannot write " + path);
}

}  // namespace

int main(int argc, char** argv) {
    pvbench::ExportFieldsOptions args;
    if (int rc = 0; !pvbench::commandLine(argc, argv, args, rc)) return rc;
    try {
        const std::string& name = args.dataset;
        const std::string& out = args.out;
        const int n = args.dims;
        if (!pv::findGenerator(name)) throw std::runtime_error("unknown data set " + name);
        pv::FieldSet fs = pv::deriveFields(pv::generate(name, {n, n, n}), pv::WChoice::parse("a"));
        std::string stem = out + "/" + name + "-" + std::to_string(n);
        writeRaw(stem + "-v.f32", fs.v);
        writeRaw(stem + "-w.f32", fs.w);
        const pv::Lattice& L = fs.v.lattice;
        Json o;
        o["benchmark"] = "export-fields";
        o["machine"] = pvbench::machineJson();
        o["dataset"] = name;
        o["dims"] = pvbench::dims3(L.dims);
        o["origin"] = pvbench::vec3(L.origin);
        o["spacing"] = pvbench::vec3(L.spacing);
        o["w"] = "a";
        o["f_scale"] = num(fs.fScale, "%.9g");
        o["v_file"] = stem + "-v.f32";
        o["w_file"] = stem + "-w.f32";
        if (args.extract) {
            pv::LineOptions lo;
            lo.tolerance = 1e-5;
            lo.minStrength = 0;  // every line, as the peer's filter finds them
            pv::ExtractResult r;
            std::vector<double> all;
            for (int k = 0; k < args.repeat; ++k)
                all.push_back(pvbench::medianSeconds(1, [&] { r = pv::extractFieldLines(fs, lo); }));
            writeLines(stem + "-lines.json", r);
            std::size_t pts = 0;
            for (const auto& l : r.lines) pts += l.points.size();
            Json e;
            e["method"] = "Bernstein face flags + tensor-product subdivision to 1e-5, chained (in process)";
            e["seconds"] = num(pvbench::median(all), "%.5f");
            Json& allJ = e["all_seconds"] = Json::array();
            for (double t : all) allJ.push_back(num(t, "%.5f"));
            e["polylines"] = r.lines.size();
            e["points"] = pts;
            e["faces_kept"] = r.facesKept;
            e["lines_file"] = stem + "-lines.json";
            o["pvcast_extract"] = e;
        }
        std::printf("%s\n", pv::jsonText(o).c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pvcast-export-fields: error: %s\n", e.what());
        return 1;
    }
}
