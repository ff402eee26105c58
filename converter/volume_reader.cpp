// openVolume's dispatch (extension first, then the file's first bytes), shared lattice checks, readVolume.
#include "converter/volume_reader.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <vector>

#include "converter/fluid_mask.h"
#include "converter/gerris_location.h"
#include "converter/input_file.h"
#include "converter/reader_formats.h"
#include "converter/text_parse.h"
#include "core/cancel.h"
#include "core/error.h"
#include "core/lattice_check.h"

namespace pv {

void VolumeReader::checkSliceRange(int k0, int k1) const {
    if (k0 < 0 || k1 < k0 || k1 > lattice_.dims[2])
        throw Error("'" + path_ + "': slices [" + std::to_string(k0) + ", " + std::to_string(k1) +
                    ") are outside 0.." + std::to_string(lattice_.dims[2]));
}

void checkLattice(const std::string& path, const Lattice& l, int components, Shape shape) {
    const std::string where = "'" + path + "': ";
    if (components < 1 || components > 1024)
        throw Error(where + std::to_string(components) + " components per node is out of range (1..1024)");
    if (shape == Shape::Frame) {
        if (l.dims[0] < 2 || l.dims[1] < 2 || l.dims[2] != 1)
            throw Error(where + "a 2D frame needs dims NX NY 1 with NX, NY >= 2, got " + text::dimsText(l.dims));
    } else {
        try {
            // Streaming readers hold a few planes, not the lattice: the bound here only rules out dims no file could
            // back (the formats then check the data's size against them); what is allocated whole checks the
            // machine's memory where it allocates (dense loads, generators, Gerris text).
            checkDims(l.dims, components, kMaxLatticeBytes);
        } catch (const Error& e) {
            throw Error(where + e.what());
        }
    }
    try {
        checkSpacing(l);
    } catch (const Error& e) {
        throw Error(where + e.what());
    }
}

namespace {

enum class Format { Raw, Nrrd, VtkLegacy, Vti, Vdb, Gerris, Pvb, Unknown };

Format byExtension(const std::string& path) {
    const std::string ext = text::lower(std::filesystem::path(path).extension().string());
    if (ext == ".raw" || ext == ".bin" || ext == ".dat") return Format::Raw;
    if (ext == ".nhdr" || ext == ".nrrd") return Format::Nrrd;
    if (ext == ".vtk") return Format::VtkLegacy;
    if (ext == ".vti") return Format::Vti;
    if (ext == ".vdb") return Format::Vdb;
    if (ext == ".pvb") return Format::Pvb;
    return Format::Unknown;
}

Format byContent(const std::string& path) {
    InputFile f(path);
    char head[64] = {};
    const std::size_t n = f.readSome(0, head, sizeof head - 1);
    const std::string s(head, n);
    if (s.rfind("NRRD000", 0) == 0) return Format::Nrrd;
    if (s.rfind("# vtk DataFile", 0) == 0) return Format::VtkLegacy;
    if (s.rfind("<?xml", 0) == 0 || s.rfind("<VTKFile", 0) == 0 || s.rfind("\xEF\xBB\xBF<?xml", 0) == 0)
        return Format::Vti;
    // OpenVDB files start with the 64-bit magic number 0x56444220 (" BDV" little-endian).
    if (n >= 8 && std::memcmp(head, "\x20\x42\x44\x56\0\0\0\0", 8) == 0) return Format::Vdb;
    if (looksLikeGerrisLocation(s)) return Format::Gerris;
    if (n >= 8 && std::memcmp(head, "PVBRICK\0", 8) == 0) return Format::Pvb;
    return Format::Unknown;
}

}  // namespace

std::unique_ptr<VolumeReader> openAnyVolume(const std::string& path, const ReaderOptions& opts, Shape shape) {
    Format f = byExtension(path);
    if (f == Format::Unknown) f = byContent(path);
    else if (f == Format::Raw) {
        const Format c = byContent(path);  // solver output named .dat, or a container renamed
        if (c == Format::Gerris || c == Format::Pvb) f = c;
    }
    if (f == Format::Unknown && opts.haveDims) f = Format::Raw;
    // A .vti or .vdb names its mask's array or grid itself; other formats name a scalar file beside them.
    auto masked = [&](std::unique_ptr<VolumeReader> r) {
        return opts.maskArray.empty() ? std::move(r) : withMaskFile(std::move(r), opts.maskArray, opts);
    };
    switch (f) {
        case Format::Raw: return masked(openRawVolume(path, opts, shape));
        case Format::Nrrd: return masked(openNrrdVolume(path, shape));
        case Format::VtkLegacy: return masked(openVtkLegacyVolume(path, opts, shape));
        case Format::Vti: return openVtiVolume(path, opts, shape);
        case Format::Vdb: return openVdbVolume(path, opts, shape);
        case Format::Gerris: return masked(openGerrisVolume(path, opts, shape));
        case Format::Pvb:
            { InputFile probe(path); }  // a FIFO or directory named .pvb is refused as what it is
            throw Error("'" + path + "' is a .pvb container, which is converter output, not input: render, extract or "
                        "info it directly, or convert the field it was made from");
        case Format::Unknown: break;
    }
    throw Error("'" + path +
                "': unknown input format (expected .raw with --dims, .nhdr/.nrrd, .vtk, .vti, .vdb or Gerris OutputLocation text)");
}

std::unique_ptr<VolumeReader> openVolume(const std::string& path, const ReaderOptions& opts) {
    return openAnyVolume(path, opts, Shape::Volume);
}

void VolumeReader::readFluid(int k0, int k1, std::uint8_t* out) {
    checkSliceRange(k0, k1);
    std::fill_n(out, std::size_t(lattice_.dims[0]) * std::size_t(lattice_.dims[1]) * std::size_t(k1 - k0), std::uint8_t(1));
}

MarkCounts readMarked(VolumeReader& reader, int k0, int k1, float* out, NanPolicy nan) {
    reader.readSlices(k0, k1, out);
    const int c = reader.components();
    const std::size_t nodes = std::size_t(reader.lattice().dims[0]) * std::size_t(reader.lattice().dims[1]) * std::size_t(k1 - k0);
    const std::size_t n = nodes * std::size_t(c);
    MarkCounts m;
    // Counted by their exponent bits first, a loop the compiler vectorises; most inputs have none.
    const auto* bits = reinterpret_cast<const std::uint32_t*>(out);
    std::uint64_t bad = 0;
    for (std::size_t i = 0; i < n; ++i) bad += (bits[i] & 0x7f800000u) == 0x7f800000u;
    constexpr float kNoFluid = std::numeric_limits<float>::quiet_NaN();
    auto markNode = [&](std::size_t q) {
        for (int k = 0; k < c; ++k) out[q * std::size_t(c) + std::size_t(k)] = kNoFluid;
    };
    if (bad > 0) {
        if (nan == NanPolicy::Solid) {
            for (std::size_t q = 0; q < nodes; ++q) {
                bool finite = true;
                for (int k = 0; k < c; ++k) finite = finite && std::isfinite(out[q * std::size_t(c) + std::size_t(k)]);
                if (!finite) markNode(q);
            }
        } else {
            m.nonFinite = bad;
            if (nan == NanPolicy::Zero)
                for (std::size_t i = 0; i < n; ++i)
                    if (!std::isfinite(out[i])) out[i] = 0.f;
        }
    }
    if (reader.hasSolids()) {
        thread_local std::vector<std::uint8_t> fluid;
        fluid.resize(nodes);
        reader.readFluid(k0, k1, fluid.data());
        for (std::size_t q = 0; q < nodes; ++q)
            if (!fluid[q]) markNode(q);
    }
    if (bad > 0 || reader.hasSolids())
        for (std::size_t q = 0; q < nodes; ++q) m.solidNodes += !std::isfinite(out[q * std::size_t(c)]);
    return m;
}

Grid readVolume(VolumeReader& reader) {
    Grid g(reader.lattice(), reader.components());
    // Slab by slab, so a long read can be interrupted (core/cancel.h) between slabs.
    const int nz = reader.lattice().dims[2];
    const std::size_t plane = std::size_t(g.dims()[0]) * std::size_t(g.dims()[1]) * std::size_t(g.components);
    constexpr int kSlab = 16;
    for (int k = 0; k < nz; k += kSlab) {
        checkCancelled();
        reader.readSlices(k, std::min(nz, k + kSlab), g.data.data() + std::size_t(k) * plane);
    }
    return g;
}

}  // namespace pv
