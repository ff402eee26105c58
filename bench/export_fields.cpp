// Writes a data set's v and w (pvcast's own derivation) as raw float32 for the VTK peer, and times pvcast's extraction on them.
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_common.h"
#include "core/extract.h"

namespace {

using pvbench::Obj;

void writeRaw(const std::string& path, const pv::Grid& g) {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(g.data.data()), std::streamsize(g.data.size() * sizeof(float)));
    if (!f) throw std::runtime_error("cannot write " + path);
}

// The polylines as JSON, points in world coordinates with their class, so the peer script measures both
// extractions against the exact lines with one piece of code.
void writeLines(const std::string& path, const pv::ExtractResult& r) {
    std::ofstream f(path);
    f << "[";
    for (std::size_t i = 0; i < r.lines.size(); ++i) {
        const pv::PolyLine& l = r.lines[i];
        f << (i ? ",\n" : "\n") << "{\"closed\": " << (l.closed ? "true" : "false") << ", \"points\": [";
        for (std::size_t k = 0; k < l.points.size(); ++k)
            f << (k ? ", " : "") << "[" << pvbench::jnum(l.points[k][0], "%.9g") << ", "
              << pvbench::jnum(l.points[k][1], "%.9g") << ", " << pvbench::jnum(l.points[k][2], "%.9g") << "]";
        f << "], \"cls\": [";
        for (std::size_t k = 0; k < l.cls.size(); ++k) f << (k ? ", " : "") << l.cls[k];
        f << "]}";
    }
    f << "\n]\n";
    if (!f) throw std::runtime_error("cannot write " + path);
}

}  // namespace

int main(int argc, char** argv) {
    try {
        std::string name = "stuart", out = ".";
        int n = 128, repeat = 3;
        bool extract = false;
        pvbench::forEachOption(argc, argv, [&](const std::string& s, const std::function<std::string()>& next) {
            if (s == "--dataset") name = next();
            else if (s == "--dims") n = std::stoi(next());
            else if (s == "--out") out = next();
            else if (s == "--extract") extract = true;
            else if (s == "--repeat") repeat = std::stoi(next());
            else if (s == "--help" || s == "-h") {
                std::printf(
                    "usage: pvcast-export-fields [--dataset NAME] [--dims N] [--out DIR] [--extract [--repeat K]]\n"
                    "  writes DIR/NAME-N-v.f32, DIR/NAME-N-w.f32 (x fastest, xyz interleaved) and prints JSON with the\n"
                    "  lattice; --extract also times face flags + subdivision (median of K) and writes DIR/NAME-N-lines.json\n");
                std::exit(0);
            } else throw std::runtime_error("unknown option " + s);
        });
        if (!pv::findGenerator(name)) throw std::runtime_error("unknown data set " + name);
        pv::FieldSet fs = pv::deriveFields(pv::generate(name, {n, n, n}), pv::WChoice::parse("a"));
        std::string stem = out + "/" + name + "-" + std::to_string(n);
        writeRaw(stem + "-v.f32", fs.v);
        writeRaw(stem + "-w.f32", fs.w);
        const pv::Lattice& L = fs.v.lattice;
        Obj o;
        o.str("benchmark", "export-fields").raw("machine", pvbench::machineJson()).str("dataset", name);
        o.raw("dims", pvbench::jdims(L.dims)).raw("origin", pvbench::jvec(L.origin)).raw("spacing", pvbench::jvec(L.spacing));
        o.str("w", "a").num("f_scale", fs.fScale, "%.9g");
        o.str("v_file", stem + "-v.f32").str("w_file", stem + "-w.f32");
        if (extract) {
            pv::ExtractOptions eo;
            eo.tolerance = 1e-5;
            pv::ExtractResult r;
            std::vector<double> all;
            for (int k = 0; k < repeat; ++k)
                all.push_back(pvbench::medianSeconds(1, [&] { r = pv::extractLines(fs, pv::computeFaceFlags(fs), eo); }));
            std::vector<std::string> allJ;
            for (double t : all) allJ.push_back(pvbench::jnum(t, "%.5f"));
            writeLines(stem + "-lines.json", r);
            std::size_t pts = 0;
            for (const auto& l : r.lines) pts += l.points.size();
            Obj e;
            e.str("method", "Bernstein face flags + tensor-product subdivision to 1e-5, chained (in process)");
            e.num("seconds", pvbench::median(all), "%.5f").raw("all_seconds", pvbench::jarr(allJ));
            e.integer("polylines", (long long)r.lines.size()).integer("points", (long long)pts);
            e.integer("faces_kept", (long long)r.facesKept).str("lines_file", stem + "-lines.json");
            o.raw("pvcast_extract", e.json());
        }
        std::printf("%s\n", o.json().c_str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pvcast-export-fields: error: %s\n", e.what());
        return 1;
    }
}
