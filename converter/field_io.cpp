// Whole-grid field I/O: raw and NRRD writers (atomic), and whole-grid readers over the converter's streaming ones.
#include "converter/field_io.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <vector>

#include "converter/reader_formats.h"
#include "converter/text_parse.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/vtk_xml.h"

namespace pv {

namespace {

namespace fs = std::filesystem;

// ---- writer helpers ---------------------------------------------------------------------------

bool hostIsLittle() {
    const std::uint16_t one = 1;
    unsigned char first;
    std::memcpy(&first, &one, 1);
    return first == 1;
}

void swapEach(unsigned char* bytes, std::size_t elemSize, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) std::reverse(bytes + i * elemSize, bytes + (i + 1) * elemSize);
}

// Writes the samples as little-endian float32.
void writeSamples(AtomicFile& out, const std::vector<float>& data) {
    if (hostIsLittle()) {
        out.write(data.data(), data.size() * sizeof(float));
        return;
    }
    std::vector<float> chunk(std::size_t(1) << 16);
    for (std::size_t done = 0; done < data.size();) {
        std::size_t n = std::min(chunk.size(), data.size() - done);
        std::copy_n(data.begin() + std::ptrdiff_t(done), n, chunk.begin());
        swapEach(reinterpret_cast<unsigned char*>(chunk.data()), sizeof(float), n);
        out.write(chunk.data(), n * sizeof(float));
        done += n;
    }
}

void checkGridSize(const std::string& path, const Grid& g) {
    const std::size_t need = g.lattice.nodeCount() * std::size_t(std::max(g.components, 0));
    if (g.components < 1 || g.data.size() != need)
        throw Error("cannot write '" + path + "': grid holds " + std::to_string(g.data.size()) + " floats but dims " +
                    text::dimsText(g.dims()) + " with " + std::to_string(g.components) + " components need " +
                    std::to_string(need));
}

std::string headerText(const Lattice& l, int components) {
    using text::numberText;
    const bool vec = components > 1;
    std::string h = "NRRD0004\n# pvcast field\ntype: float\n";
    h += std::string("dimension: ") + (vec ? "4" : "3") + "\nspace dimension: 3\nsizes:";
    if (vec) h += " " + std::to_string(components);
    h += " " + text::dimsText(l.dims) + "\nkinds: " + (vec ? "vector " : "") + "domain domain domain\n";
    h += "encoding: raw\nendian: little\nspace origin: (" + numberText(l.origin[0]) + "," + numberText(l.origin[1]) +
         "," + numberText(l.origin[2]) + ")\nspace directions:" + (vec ? " none" : "");
    const std::string s0 = numberText(l.spacing[0]), s1 = numberText(l.spacing[1]), s2 = numberText(l.spacing[2]);
    h += " (" + s0 + ",0,0) (0," + s1 + ",0) (0,0," + s2 + ")\n";
    return h;
}

std::string extensionOf(const std::string& path) { return text::lower(fs::path(path).extension().string()); }

ReaderOptions readerOptions(const RawOptions& opts) {
    ReaderOptions r;
    r.dims = opts.dims;
    r.origin = opts.origin;
    r.spacing = opts.spacing;
    r.haveDims = opts.haveDims;
    r.components = opts.components;
    return r;
}

}  // namespace

// ---- public API -------------------------------------------------------------------------------

// The readers live in converter/; these are the whole-grid conveniences over them.
Grid readRaw(const std::string& path, const RawOptions& opts) {
    return readVolume(*openRawVolume(path, readerOptions(opts), Shape::Volume));
}

Grid readNrrd(const std::string& nhdrPath) { return readVolume(*openNrrdVolume(nhdrPath, Shape::Volume)); }

namespace {

// A NRRD of `header` and the samples `write` puts into a file: attached for .nrrd, else a .nhdr header beside a .raw
// data file, written first, so a header on disk never names a data file that is not there yet. Both atomically.
void writeNrrdFiles(const std::string& nhdrPath, std::string header, const std::function<void(AtomicFile&)>& write) {
    if (extensionOf(nhdrPath) == ".nrrd") {
        header += "\n";  // the blank line that separates an attached header from its data
        AtomicFile out(nhdrPath);
        out.write(header.data(), header.size());
        write(out);
        out.commit();
        return;
    }
    const fs::path hp(nhdrPath);
    const std::string dataName = hp.stem().string() + ".raw";
    const fs::path dataPath = hp.parent_path() / dataName;
    if (dataPath == hp)
        throw Error("cannot write '" + nhdrPath + "': header and data file would both be named '" + dataName +
                    "'; use a .nhdr or .nrrd extension");
    {
        AtomicFile out(dataPath.string());
        write(out);
        out.commit();
    }
    header += "data file: " + dataName + "\n";
    writeFileAtomically(nhdrPath, header);
}

}  // namespace

void writeNrrd(const std::string& nhdrPath, const Grid& g) {
    checkGridSize(nhdrPath, g);
    writeNrrdFiles(nhdrPath, headerText(g.lattice, g.components), [&](AtomicFile& out) { writeSamples(out, g.data); });
}

void writeNrrd(const std::string& nhdrPath, VolumeReader& reader) {
    const Lattice& l = reader.lattice();
    const int comps = reader.components();
    std::string header = headerText(l, comps);
    if (!std::isnan(reader.time())) header += "time:=" + text::numberText(reader.time()) + "\n";
    // A few slices at a time: 8 MiB of floats, at least one slice.
    const std::size_t slice = std::size_t(l.dims[0]) * std::size_t(l.dims[1]) * std::size_t(comps);
    const int per = int(std::max<std::size_t>(1, (std::size_t(8) << 20) / sizeof(float) / std::max<std::size_t>(slice, 1)));
    std::vector<float> buf;
    writeNrrdFiles(nhdrPath, header, [&](AtomicFile& out) {
        for (int k0 = 0; k0 < l.dims[2]; k0 += per) {
            const int k1 = std::min(l.dims[2], k0 + per);
            buf.resize(std::size_t(k1 - k0) * slice);
            reader.readSlices(k0, k1, buf.data());
            writeSamples(out, buf);
        }
    });
}

void writeRaw(const std::string& path, const Grid& g) {
    checkGridSize(path, g);
    AtomicFile out(path);
    writeSamples(out, g.data);
    out.commit();
}

void writeVti(const std::string& path, const Grid& g) {
    checkGridSize(path, g);
    const Lattice& l = g.lattice;
    const std::string extent = "0 " + std::to_string(l.dims[0] - 1) + " 0 " + std::to_string(l.dims[1] - 1) + " 0 " +
                               std::to_string(l.dims[2] - 1);
    const std::string name = g.components == 3 ? "velocity" : "scalars";
    VtkXmlAppended x;
    std::string body = "<ImageData WholeExtent=\"" + extent + "\" Origin=\"" + xmlNumber(l.origin[0]) + " " +
                       xmlNumber(l.origin[1]) + " " + xmlNumber(l.origin[2]) + "\" Spacing=\"" + xmlNumber(l.spacing[0]) +
                       " " + xmlNumber(l.spacing[1]) + " " + xmlNumber(l.spacing[2]) + "\">\n<Piece Extent=\"" + extent +
                       "\">\n<PointData " + (g.components == 3 ? "Vectors" : "Scalars") + "=\"" + name + "\">\n";
    body += x.array("Float32", name, g.components, g.data) + "</PointData>\n<CellData/>\n</Piece>\n</ImageData>\n";
    x.write(path, "ImageData", body);
}

Grid readField(const std::string& path, const RawOptions& opts) {
    Grid g = readVolume(*openVolume(path, readerOptions(opts)));
    if (std::size_t bad = countNonFinite(g))
        throw Error("'" + path + "' contains " + std::to_string(bad) + " NaN/Inf values; refusing");
    return g;
}

}  // namespace pv
