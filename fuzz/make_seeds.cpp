// Writes the fuzzers' seed corpora from the analytic fields: one small valid file per format and encoding, so the
// fuzzers start from inputs the readers accept (the committed VTK fixtures, written by VTK itself, join the VTK ones).
#include <openvdb/openvdb.h>
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "converter/convert.h"
#include "converter/field_io.h"
#include "converter/generator_reader.h"
#include "core/generators.h"
#include "render/camera_file.h"

namespace fs = std::filesystem;

namespace {

fs::path root;

void put(const std::string& target, const std::string& name, const std::string& bytes) {
    fs::create_directories(root / target);
    std::ofstream(root / target / name, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

std::string floats(const std::vector<float>& v, bool big) {
    std::string s(v.size() * 4, '\0');
    std::memcpy(&s[0], v.data(), s.size());
    if (big)
        for (std::size_t i = 0; i < s.size(); i += 4) std::swap(s[i], s[i + 3]), std::swap(s[i + 1], s[i + 2]);
    return s;
}

std::string doubles(const std::vector<float>& v) {
    std::vector<double> d(v.begin(), v.end());
    std::string s(d.size() * 8, '\0');
    std::memcpy(&s[0], d.data(), s.size());
    return s;
}

std::string gzip(const std::string& data, bool gzipHeader) {
    z_stream z{};
    deflateInit2(&z, 6, Z_DEFLATED, gzipHeader ? 16 + MAX_WBITS : MAX_WBITS, 8, Z_DEFAULT_STRATEGY);
    std::string out(deflateBound(&z, uLong(data.size())) + 64, '\0');
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
    z.avail_in = uInt(data.size());
    z.next_out = reinterpret_cast<Bytef*>(&out[0]);
    z.avail_out = uInt(out.size());
    deflate(&z, Z_FINISH);
    out.resize(z.total_out);
    deflateEnd(&z);
    return out;
}

std::string base64(const std::string& in) {
    static const char* const t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < in.size(); i += 3) {
        unsigned v = unsigned(static_cast<unsigned char>(in[i])) << 16;
        if (i + 1 < in.size()) v |= unsigned(static_cast<unsigned char>(in[i + 1])) << 8;
        if (i + 2 < in.size()) v |= unsigned(static_cast<unsigned char>(in[i + 2]));
        out += t[(v >> 18) & 63];
        out += t[(v >> 12) & 63];
        out += i + 1 < in.size() ? t[(v >> 6) & 63] : '=';
        out += i + 2 < in.size() ? t[v & 63] : '=';
    }
    return out;
}

std::string u32(std::uint32_t x) { return std::string(reinterpret_cast<const char*>(&x), 4); }

std::string asciiValues(const std::vector<float>& v) {
    std::string s;
    char buf[32];
    for (float x : v) {
        std::snprintf(buf, sizeof buf, "%.9g ", double(x));
        s += buf;
    }
    return s;
}

void rawSeeds(const pv::Grid& g) {
    const pv::Dims& d = g.dims();
    const std::string dims{char(d[0] - 2), char(d[1] - 2), char(d[2] - 2)};
    put("raw", "f32le", dims + char(2 << 2) + floats(g.data, false));
    put("raw", "f32be", dims + char((2 << 2) | 2) + floats(g.data, true));
    put("raw", "f64le", dims + char((2 << 2) | 1) + doubles(g.data));
}

std::string nrrdHeader(const pv::Grid& g, const std::string& encoding) {
    const pv::Dims& d = g.dims();
    return "NRRD0005\n# pvcast fuzz seed\ntype: float\ndimension: 4\nsizes: 3 " + std::to_string(d[0]) + " " +
           std::to_string(d[1]) + " " + std::to_string(d[2]) + "\nkinds: vector domain domain domain\nencoding: " +
           encoding + "\nendian: little\nspace dimension: 3\nspace origin: (-2,-2,0)\n"
           "space directions: none (0.5,0,0) (0,0.5,0) (0,0,0.5)\n\n";
}

void nrrdSeeds(const pv::Grid& g) {
    put("nrrd", "attached-raw.nrrd", nrrdHeader(g, "raw") + floats(g.data, false));
    put("nrrd", "attached-gzip.nrrd", nrrdHeader(g, "gzip") + gzip(floats(g.data, false), true));
}

void vtkSeeds(const pv::Grid& g) {
    const pv::Dims& d = g.dims();
    const std::string head = "# vtk DataFile Version 3.0\nfuzz seed\n";
    const std::string geometry = "DATASET STRUCTURED_POINTS\nDIMENSIONS " + std::to_string(d[0]) + " " +
                                 std::to_string(d[1]) + " " + std::to_string(d[2]) +
                                 "\nORIGIN -2 -2 0\nSPACING 0.5 0.5 0.5\nPOINT_DATA " + std::to_string(g.lattice.nodeCount()) + "\n";
    std::vector<float> scalar(g.lattice.nodeCount());
    for (std::size_t i = 0; i < scalar.size(); ++i) scalar[i] = g.data[3 * i];
    put("vtk", "ascii.vtk", head + "ASCII\n" + geometry + "SCALARS p float 1\nLOOKUP_TABLE default\n" + asciiValues(scalar) +
                                "\nVECTORS velocity float\n" + asciiValues(g.data) + "\n");
    put("vtk", "binary.vtk", head + "BINARY\n" + geometry + "VECTORS velocity float\n" + floats(g.data, true) + "\n" +
                                 "FIELD FieldData 1\nextra 1 " + std::to_string(scalar.size()) + " float\n" +
                                 floats(scalar, true) + "\n");
}

std::string vtiDocument(const pv::Grid& g, const std::string& arrayTag, const std::string& tail,
                        const std::string& compressor = "") {
    const pv::Dims& d = g.dims();
    const std::string extent = "0 " + std::to_string(d[0] - 1) + " 0 " + std::to_string(d[1] - 1) + " 0 " + std::to_string(d[2] - 1);
    return "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\" "
           "header_type=\"UInt32\"" + compressor + ">\n<ImageData WholeExtent=\"" + extent +
           "\" Origin=\"-2 -2 0\" Spacing=\"0.5 0.5 0.5\" Direction=\"1 0 0 0 1 0 0 0 1\">\n<Piece Extent=\"" + extent +
           "\"><PointData>\n" + arrayTag + "</PointData></Piece></ImageData>\n" + tail + "</VTKFile>\n";
}

void vtiSeeds(const pv::Grid& g) {
    const std::string bytes = floats(g.data, false);
    const std::string open = "<DataArray type=\"Float32\" Name=\"velocity\" NumberOfComponents=\"3\" format=";
    put("vti", "ascii.vti", vtiDocument(g, open + "\"ascii\">" + asciiValues(g.data) + "</DataArray>\n", ""));
    put("vti", "binary.vti", vtiDocument(g, open + "\"binary\">" + base64(u32(std::uint32_t(bytes.size())) + bytes) +
                                                "</DataArray>\n", ""));
    put("vti", "appended-raw.vti", vtiDocument(g, open + "\"appended\" offset=\"0\"/>\n",
                                               "<AppendedData encoding=\"raw\">_" + u32(std::uint32_t(bytes.size())) + bytes +
                                                   "\n</AppendedData>\n"));
    // vtkZLibDataCompressor: [blocks][block size][last block size][compressed sizes], then the blocks.
    const std::string half = bytes.substr(0, bytes.size() / 2), rest = bytes.substr(bytes.size() / 2);
    if (half.size() == rest.size()) {
        const std::string z1 = gzip(half, false), z2 = gzip(rest, false);
        const std::string header = u32(2) + u32(std::uint32_t(half.size())) + u32(0) + u32(std::uint32_t(z1.size())) +
                                   u32(std::uint32_t(z2.size()));
        put("vti", "appended-zlib.vti", vtiDocument(g, open + "\"appended\" offset=\"0\"/>\n",
                                                    "<AppendedData encoding=\"raw\">_" + header + z1 + z2 + "\n</AppendedData>\n",
                                                    " compressor=\"vtkZLibDataCompressor\""));
    }
}

void vdbSeeds(const pv::Grid& g) {
    openvdb::initialize();
    auto v = openvdb::Vec3SGrid::create(openvdb::Vec3f(0.f));
    v->setName("velocity");
    v->setTransform(openvdb::math::Transform::createLinearTransform(0.5));
    auto acc = v->getAccessor();
    const pv::Dims& d = g.dims();
    for (int k = 0; k < d[2]; ++k)
        for (int j = 0; j < d[1]; ++j)
            for (int i = 0; i < d[0]; ++i) {
                const float* p = g.at(i, j, k);
                acc.setValue(openvdb::Coord(i, j, k), openvdb::Vec3f(p[0], p[1], p[2]));
            }
    const fs::path out = root / "vdb" / "velocity.vdb";
    fs::create_directories(out.parent_path());
    openvdb::io::File(out.string()).write({v});
}

void gerrisSeeds() {
    // The Stuart vortex's (u, v) on a 6 x 5 grid at two times, as Gerris' OutputLocation prints it, one solid point.
    std::string s = "# 1:t 2:x 3:y 4:z 5:P 6:Pmac 7:U 8:V 9:T\n";
    char line[256];
    for (double t : {0.0, 0.5})
        for (int j = 0; j < 5; ++j)
            for (int i = 0; i < 6; ++i) {
                if (i == 2 && j == 2) continue;
                const double x = -1 + 0.4 * i, y = -1 + 0.5 * j, D = 4 * std::cosh(y) - std::cos(x - t);
                std::snprintf(line, sizeof line, "%g %g %g 0 0 0 %.6g %.6g 0\n", t, x, y,
                              (4 * std::sinh(y) + 4 * std::cosh(y) - std::cos(x - t)) / D, -std::sin(x - t) / D);
                s += line;
            }
    put("gerris", "stuart.txt", s);
}

void pvbSeeds() {
    for (auto [name, n] : {std::pair{"moving-center", 12}, std::pair{"stuart", 10}}) {
        const fs::path out = root / "pvb" / (std::string(name) + ".pvb");
        fs::create_directories(out.parent_path());
        pv::convertToPvb([name = name, n = n] { return pv::openGenerator(name, {n, n, n}, 0.0); }, out.string(),
                         pv::ConvertOptions{});
    }
}

// A camera as pvcast writes it, one with every optional property, and ParaView's own file (the fixture).
void pvccSeeds(const fs::path& fixtures) {
    pv::CameraSpec c;
    c.position = pv::Vec3d{1.25, -7.5, 3.0625};
    c.target = pv::Vec3d{-2.5, 0.125, 0.5};
    c.up = pv::Vec3d{0.25, 0, 1};
    c.fovDeg = 35;
    put("pvcc", "pvcast.pvcc", pv::pvccText(c));
    if (fs::exists(fixtures / "paraview_written.pvcc")) {
        std::ifstream in(fixtures / "paraview_written.pvcc", std::ios::binary);
        put("pvcc", "paraview.pvcc", std::string(std::istreambuf_iterator<char>(in), {}));
    }
}

// Every script event once, with and without frame counts and comments.
void scriptSeeds() {
    put("script", "all.txt",
        "# every event\nwait\norbit 30\norbit 40 15 8\nzoom 1.3\nzoom 0.5 4\npan 0.1 -0.2\npan 1 1 3\n"
        "set --min-swirl 0.5 --dvr on\nset --color-by swirl --colormap magma\nview far\nview close-up\nview reset\n"
        "frames 3\nscreenshot a.png\ncapture b.png\nsave-camera c.pvcc\nload-camera c.pvcc\nprint-command d.cmd\n"
        "panel off\nhelp on\nquit\n");
    put("script", "short.txt", "orbit 10 5 2 # a comment\nwait\nquit");
}

// Command lines as NUL-separated words, and a `set` (first byte 0).
void flagSeeds() {
    auto argv = [](const std::vector<std::string>& w) {
        std::string s;
        for (std::size_t i = 0; i < w.size(); ++i) s += (i ? std::string(1, '\0') : "") + w[i];
        return s;
    };
    put("flags", "render", argv({"render", "stuart", "--dims", "40", "40", "40", "--width", "96", "--height", "64",
                                 "--camera-position", "1", "2", "3", "--camera-target", "0", "0", "0", "--fov", "35",
                                 "--radius", "0.1", "--min-swirl", "0.5", "--skip", "mask", "--tubes", "sphere", "--dvr",
                                 "on", "--color-by", "swirl", "--colormap", "magma", "--color-range", "0", "1", "--show",
                                 "cores", "--backend", "cpu", "--vram-budget", "64", "-o", "x.png"}));
    put("flags", "convert", argv({"convert", "v.raw", "--dims", "8", "8", "8", "--spacing", "1", "1", "1", "--origin",
                                  "0", "0", "0", "--type", "f64", "--endian", "big", "--w", "b", "--radius", "2",
                                  "--nan", "zero", "--level", "5", "--min-strength", "0.2", "-o", "x.pvb"}));
    put("flags", "view", argv({"view", "x.pvb", "--script", "s.txt", "--frame-log", "f.jsonl", "--coarse-stride", "8",
                               "--camera", "c.pvcc"}));
    put("flags", "extract", argv({"extract", "@frames.txt", "--time-series", "--dt", "0.5", "--tolerance", "1e-6",
                                  "-o", "x.vtk"}));
    put("flags", "set", std::string(1, '\0') + argv({"--min-swirl", "0.5", "--dvr", "on", "--width", "64"}));
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2 && argc != 3) {
        std::fprintf(stderr, "usage: %s CORPUS_DIR [VTK_FIXTURE_DIR]\n", argv[0]);
        return 2;
    }
    root = argv[1];
    const pv::Grid g = pv::generate("moving-center", {6, 5, 4});
    rawSeeds(g);
    nrrdSeeds(g);
    vtkSeeds(g);
    vtiSeeds(g);
    vdbSeeds(g);
    gerrisSeeds();
    pvbSeeds();
    pvccSeeds(fs::path(argc == 3 ? argv[2] : ".").parent_path());
    scriptSeeds();
    flagSeeds();
    if (argc == 3)
        for (const auto& e : fs::directory_iterator(argv[2]))
            fs::copy_file(e.path(), root / (e.path().extension() == ".vtk" ? "vtk" : "vti") / e.path().filename(),
                          fs::copy_options::overwrite_existing);
    std::printf("seeds written to %s\n", argv[1]);
    return 0;
}
