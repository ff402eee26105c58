// VTK XML ImageData input (.vti): expat parses the XML; point arrays in ascii, binary (base64) or appended form,
// optionally zlib-compressed. Raw appended data is read in place with pread (compressed blocks on demand);
// base64 payloads are decoded into memory at open time (compressed ones stay compressed until read).
#include <expat.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "converter/array_reader.h"
#include "converter/ascii_source.h"
#include "converter/base64_stream.h"
#include "converter/fluid_mask.h"
#include "converter/reader_formats.h"
#include "converter/text_parse.h"
#include "converter/zlib_sources.h"
#include "core/error.h"
#include "core/printable.h"

namespace pv {

namespace {

using namespace text;

struct XmlArray {
    std::string name, type, format;
    long long comps = 1;
    long long offset = -1;                     // appended only; -2 when unparseable
    std::uint64_t textStart = 0, textEnd = 0;  // inline ascii/binary text between the tags
    bool point = false;
    bool cell = false;
};

// Everything the parse collects; expat's callbacks write here and never throw through C code.
struct VtiDocument {
    XML_Parser parser = nullptr;
    std::string error;
    bool sawRoot = false, sawImageData = false, inPointData = false, inCellData = false, inPiece = false;
    std::string fileType, byteOrder, headerType, compressor;
    std::string wholeExtent, origin, spacing, direction, pieceExtent;
    int pieces = 0;
    std::vector<XmlArray> arrays;
    long long current = -1;  // index of the DataArray whose text is being read
    bool appended = false;   // reached <AppendedData>: the XML part is over
    std::string appendedEncoding;
    std::uint64_t appendedTagEnd = 0;
};

std::string attr(const XML_Char** atts, const char* key) {
    for (int i = 0; atts[i]; i += 2)
        if (std::strcmp(atts[i], key) == 0) return atts[i + 1];
    return "";
}

bool hasAttr(const XML_Char** atts, const char* key) {
    for (int i = 0; atts[i]; i += 2)
        if (std::strcmp(atts[i], key) == 0) return true;
    return false;
}

void stopWith(VtiDocument& d, const std::string& msg) {
    if (d.error.empty()) d.error = msg;
    XML_StopParser(d.parser, XML_FALSE);
}

void XMLCALL onStart(void* user, const XML_Char* el, const XML_Char** atts) {
    auto& d = *static_cast<VtiDocument*>(user);
    try {
        const std::string name = el;
        const std::uint64_t tagStart = std::uint64_t(XML_GetCurrentByteIndex(d.parser));
        const std::uint64_t tagEnd = tagStart + std::uint64_t(XML_GetCurrentByteCount(d.parser));
        if (d.current >= 0) {
            // A child of a DataArray (VTK writes <InformationKey> elements after the data): the text ends here.
            d.arrays[std::size_t(d.current)].textEnd = tagStart;
            d.current = -1;
            return;
        }
        if (!d.sawRoot) {
            if (name != "VTKFile") return stopWith(d, "not a VTK XML file (root element is <" + shown(name) + ">)");
            d.sawRoot = true;
            d.fileType = attr(atts, "type");
            d.byteOrder = attr(atts, "byte_order");
            d.headerType = attr(atts, "header_type");
            d.compressor = attr(atts, "compressor");
            if (d.fileType != "ImageData")
                return stopWith(d, "unsupported VTK XML file type '" + shown(d.fileType) + "' (only ImageData)");
        } else if (name == "ImageData") {
            d.sawImageData = true;
            d.wholeExtent = attr(atts, "WholeExtent");
            d.origin = attr(atts, "Origin");
            d.spacing = attr(atts, "Spacing");
            d.direction = attr(atts, "Direction");
        } else if (name == "Piece") {
            ++d.pieces;
            d.inPiece = true;
            d.pieceExtent = attr(atts, "Extent");
        } else if (name == "PointData") {
            d.inPointData = d.inPiece;
        } else if (name == "CellData") {
            d.inCellData = d.inPiece;
        } else if (name == "DataArray") {
            XmlArray a;
            a.name = attr(atts, "Name");
            a.type = attr(atts, "type");
            a.format = attr(atts, "format");
            a.point = d.inPointData;
            a.cell = d.inCellData;
            if (hasAttr(atts, "NumberOfComponents")) {
                auto c = parseInt(attr(atts, "NumberOfComponents"));
                a.comps = c ? *c : -1;
            }
            if (hasAttr(atts, "offset")) {
                auto o = parseInt(attr(atts, "offset"));
                a.offset = o ? *o : -2;
            }
            a.textStart = a.textEnd = tagEnd;
            d.arrays.push_back(a);
            d.current = static_cast<long long>(d.arrays.size()) - 1;
        } else if (name == "AppendedData") {
            d.appended = true;
            d.appendedEncoding = attr(atts, "encoding");
            d.appendedTagEnd = tagEnd;
            XML_StopParser(d.parser, XML_FALSE);  // what follows may be raw binary, not XML
        }
    } catch (const std::exception& e) {
        stopWith(d, e.what());
    }
}

void XMLCALL onEnd(void* user, const XML_Char* el) {
    auto& d = *static_cast<VtiDocument*>(user);
    if (std::strcmp(el, "PointData") == 0) d.inPointData = false;
    if (std::strcmp(el, "CellData") == 0) d.inCellData = false;
    if (std::strcmp(el, "Piece") == 0) d.inPiece = false;
    if (std::strcmp(el, "DataArray") == 0 && d.current >= 0) {
        d.arrays[std::size_t(d.current)].textEnd = std::uint64_t(XML_GetCurrentByteIndex(d.parser));
        d.current = -1;
    }
}

void XMLCALL onDoctype(void* user, const XML_Char*, const XML_Char*, const XML_Char*, int) {
    // VTK never writes a DTD; refusing one rules out entity-expansion tricks.
    stopWith(*static_cast<VtiDocument*>(user), "DOCTYPE declarations are not allowed in a .vti file");
}

void parseXml(const SharedFile& file, VtiDocument& d) {
    std::unique_ptr<XML_ParserStruct, void (*)(XML_Parser)> parser(XML_ParserCreate(nullptr), XML_ParserFree);
    if (!parser) throw Error("'" + file->path() + "': cannot create an XML parser");
    d.parser = parser.get();
    XML_SetUserData(d.parser, &d);
    XML_SetElementHandler(d.parser, onStart, onEnd);
    XML_SetStartDoctypeDeclHandler(d.parser, onDoctype);
    std::vector<char> buf(std::size_t(1) << 16);
    for (std::uint64_t pos = 0;;) {
        const std::size_t n = file->readSome(pos, buf.data(), buf.size());
        pos += n;
        const bool last = n < buf.size() || pos >= file->size();
        if (XML_Parse(d.parser, buf.data(), int(n), last) != XML_STATUS_OK) {
            if (!d.error.empty()) throw Error("'" + file->path() + "': " + d.error);
            if (d.appended) return;
            throw Error("'" + file->path() + "': XML error at line " +
                        std::to_string(XML_GetCurrentLineNumber(d.parser)) + ": " +
                        XML_ErrorString(XML_GetErrorCode(d.parser)));
        }
        if (!d.error.empty()) throw Error("'" + file->path() + "': " + d.error);
        if (last) return;
    }
}

std::vector<double> numbers(const std::string& path, const std::string& what, const std::string& s, std::size_t n) {
    std::vector<double> out;
    for (const auto& w : words(s)) {
        auto v = parseDouble(w);
        if (!v) throw Error("'" + path + "': cannot parse " + what + " '" + shown(s) + "'");
        out.push_back(*v);
    }
    if (out.size() != n)
        throw Error("'" + path + "': " + what + " '" + shown(s) + "' has " + std::to_string(out.size()) + " numbers, need " +
                    std::to_string(n));
    return out;
}

// The geometry of the single piece, with a diagonal positive Direction folded into the spacing.
Lattice latticeOf(const std::string& path, const VtiDocument& d) {
    if (!d.sawImageData) throw Error("'" + path + "' has no <ImageData> element");
    if (d.pieces != 1)
        throw Error("'" + path + "' has " + std::to_string(d.pieces) + " pieces; only single-piece files are supported");
    std::vector<long long> ext;
    for (const auto& w : words(d.wholeExtent)) {
        auto v = parseInt(w);
        if (!v) throw Error("'" + path + "': cannot parse WholeExtent '" + shown(d.wholeExtent) + "'");
        ext.push_back(*v);
    }
    if (ext.size() != 6) throw Error("'" + path + "': WholeExtent '" + shown(d.wholeExtent) + "' needs 6 integers");
    if (!d.pieceExtent.empty() && words(d.pieceExtent) != words(d.wholeExtent))
        throw Error("'" + path + "': piece Extent '" + shown(d.pieceExtent) + "' differs from WholeExtent '" + shown(d.wholeExtent) +
                    "'; only whole-extent pieces are supported");
    Lattice l;
    const std::vector<double> o = d.origin.empty() ? std::vector<double>{0, 0, 0} : numbers(path, "Origin", d.origin, 3);
    const std::vector<double> s =
        d.spacing.empty() ? std::vector<double>{1, 1, 1} : numbers(path, "Spacing", d.spacing, 3);
    std::vector<double> dir{1, 0, 0, 0, 1, 0, 0, 0, 1};
    if (!d.direction.empty()) dir = numbers(path, "Direction", d.direction, 9);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
            const double v = dir[std::size_t(3 * r + c)];
            if ((r == c) ? !(v > 0 && std::isfinite(v)) : v != 0)
                throw Error("'" + path + "': Direction '" + shown(d.direction) +
                            "' is not axis-aligned with positive axes; only such image orientations are supported");
        }
    for (std::size_t a = 0; a < 3; ++a) {
        const long long lo = ext[2 * a], hi = ext[2 * a + 1];
        const long long n = hi - lo + 1;
        if (lo < -(1LL << 40) || hi > (1LL << 40) || n < 1 || n > std::numeric_limits<int>::max())
            throw Error("'" + path + "': WholeExtent '" + shown(d.wholeExtent) + "' gives " + std::to_string(n) +
                        " nodes along axis " + std::to_string(a));
        l.dims[a] = int(n);
        l.spacing[a] = s[a] * dir[4 * a];
        l.origin[a] = o[a] + double(lo) * l.spacing[a];
    }
    return l;
}

struct Encoding {
    int headerBytes = 4;  // UInt32 or UInt64 size words
    bool bigEndian = false;
    bool compressed = false;
};

Encoding encodingOf(const std::string& path, const VtiDocument& d) {
    Encoding e;
    if (d.headerType == "UInt64")
        e.headerBytes = 8;
    else if (!d.headerType.empty() && d.headerType != "UInt32")
        throw Error("'" + path + "': unsupported header_type '" + shown(d.headerType) + "' (need UInt32 or UInt64)");
    if (d.byteOrder == "BigEndian")
        e.bigEndian = true;
    else if (!d.byteOrder.empty() && d.byteOrder != "LittleEndian")
        throw Error("'" + path + "': unknown byte_order '" + shown(d.byteOrder) + "'");
    if (d.compressor == "vtkZLibDataCompressor")
        e.compressed = true;
    else if (!d.compressor.empty())
        throw Error("'" + path + "': compressor '" + shown(d.compressor) + "' is not supported (only vtkZLibDataCompressor)");
    return e;
}

std::uint64_t headerWord(ByteStream& s, const Encoding& e) {
    unsigned char b[8];
    s.pull(b, std::size_t(e.headerBytes));
    std::uint64_t v = 0;
    for (int i = 0; i < e.headerBytes; ++i) {
        const int at = e.bigEndian ? i : e.headerBytes - 1 - i;
        v = (v << 8) | b[at];
    }
    return v;
}

// [number of blocks][block size][last block size][compressed size of each block].
struct BlockHeader {
    std::uint64_t blockSize = 0, lastSize = 0, compressedTotal = 0;
    std::vector<std::uint64_t> sizes;
};

BlockHeader readBlockHeader(ByteStream& s, const Encoding& e, const std::string& what) {
    BlockHeader h;
    const std::uint64_t blocks = headerWord(s, e);
    if (blocks > s.remainingBound() / std::uint64_t(e.headerBytes))
        throw Error(what + ": compression header claims " + std::to_string(blocks) +
                    " blocks, more than the file holds (truncated or corrupt)");
    h.blockSize = headerWord(s, e);
    h.lastSize = headerWord(s, e);
    h.sizes.resize(std::size_t(blocks));
    for (auto& c : h.sizes) {
        c = headerWord(s, e);
        if (c > s.remainingBound() || h.compressedTotal + c > s.remainingBound())
            throw Error(what + ": compressed blocks need more bytes than the file holds (truncated)");
        h.compressedTotal += c;
    }
    return h;
}

void checkHolds(const std::string& what, std::uint64_t have, std::uint64_t need) {
    if (have != need)
        throw Error(what + " holds " + std::to_string(have) + " bytes but WholeExtent and NumberOfComponents need " +
                    std::to_string(need) + " (" + sizeVerdict(have, need) + ")");
}

// A base64 payload (inline binary or appended base64): decoded into memory now.
std::unique_ptr<ByteSource> decodeBase64(ByteStream& s, const Encoding& e, std::uint64_t need, const std::string& what) {
    if (!e.compressed) {
        checkHolds(what, headerWord(s, e), need);
        if (need > s.remainingBound()) throw Error(what + ": base64 data is shorter than " + std::to_string(need) + " bytes (truncated)");
        std::vector<unsigned char> bytes(need);
        s.pull(bytes.data(), bytes.size());
        return std::make_unique<MemorySource>(std::move(bytes), what);
    }
    BlockHeader h = readBlockHeader(s, e, what);
    std::vector<unsigned char> packed(h.compressedTotal);
    s.pull(packed.data(), packed.size());
    auto blocks = std::make_unique<ZlibBlockSource>(std::make_unique<MemorySource>(std::move(packed), what),
                                                    h.blockSize, h.lastSize, std::move(h.sizes), what);
    checkHolds(what, blocks->size(), need);
    return blocks;
}

// Raw appended data: read where it lies.
std::unique_ptr<ByteSource> openRawAppended(const SharedFile& file, std::uint64_t at, const Encoding& e,
                                            std::uint64_t need, const std::string& what) {
    FileStream s(file, at);
    if (!e.compressed) {
        checkHolds(what, headerWord(s, e), need);
        if (need > s.remainingBound())
            throw Error(what + " needs " + std::to_string(need) + " bytes at offset " + std::to_string(s.position()) +
                        " but the file has " + std::to_string(file->size()) + " (truncated)");
        return std::make_unique<FileRangeSource>(file, s.position(), need);
    }
    BlockHeader h = readBlockHeader(s, e, what);
    auto blocks = std::make_unique<ZlibBlockSource>(
        std::make_unique<FileRangeSource>(file, s.position(), h.compressedTotal), h.blockSize, h.lastSize,
        std::move(h.sizes), what);
    checkHolds(what, blocks->size(), need);
    return blocks;
}

// The first byte of appended data: just past the '_' that follows <AppendedData ...>.
std::uint64_t appendedStart(const SharedFile& file, const VtiDocument& d) {
    char buf[256];
    const std::size_t n = file->readSome(d.appendedTagEnd, buf, sizeof buf);
    for (std::size_t i = 0; i < n; ++i) {
        if (buf[i] == '_') return d.appendedTagEnd + i + 1;
        if (!std::isspace(static_cast<unsigned char>(buf[i]))) break;
    }
    throw Error("'" + file->path() + "': <AppendedData> does not start with '_'");
}

const XmlArray& chooseArray(const std::string& path, const VtiDocument& d, const ReaderOptions& opts, Shape shape) {
    auto usable = [&](const XmlArray& a) { return a.type == "Float32" || a.type == "Float64"; };
    std::vector<std::string> names;
    for (const auto& a : d.arrays)
        if (a.point) names.push_back(a.name + " (" + std::to_string(a.comps) + " x " + a.type + ")");
    if (!opts.array.empty()) {
        for (const auto& a : d.arrays) {
            if (!a.point || a.name != opts.array) continue;
            if (!usable(a) || !(a.comps == 3 || (shape == Shape::Frame && a.comps == 2)))
                throw Error("'" + path + "': point array '" + a.name + "' has " + std::to_string(a.comps) +
                            " components of type " + a.type + "; need " + (shape == Shape::Frame ? "2 or 3" : "3") +
                            " of Float32 or Float64");
            return a;
        }
        throw Error("'" + path + "' has no point array '" + opts.array + "' (point arrays: " + quotedList(names) + ")");
    }
    const XmlArray* found = nullptr;
    std::vector<std::string> fit;
    for (const auto& a : d.arrays)
        if (a.point && usable(a) && a.comps <= std::numeric_limits<int>::max() && defaultComponents(int(a.comps), shape)) {
            if (!found) found = &a;
            fit.push_back(a.name);
        }
    if (!found)
        throw Error("'" + path + "' has no 3-component Float32 or Float64 point array (point arrays: " +
                    quotedList(names) + ")");
    if (fit.size() > 1)
        throw Error("'" + path + "' has several vector point arrays (" + quotedList(fit) + "); pick one with --array");
    return *found;
}

// The sample type of a VTK array type name, for the types a velocity (floats) or a mask (integers) comes in.
bool sampleTypeOf(const std::string& vtkType, SampleType& t) {
    static const std::pair<const char*, SampleType> types[] = {
        {"Float32", SampleType::Float32}, {"Float64", SampleType::Float64}, {"Int8", SampleType::Int8},
        {"UInt8", SampleType::UInt8},     {"Int16", SampleType::Int16},     {"UInt16", SampleType::UInt16},
        {"Int32", SampleType::Int32},     {"UInt32", SampleType::UInt32}};
    for (const auto& [name, type] : types)
        if (vtkType == name) {
            t = type;
            return true;
        }
    return false;
}

// A reader of array `a` on lattice l (the point lattice, or the cell lattice for cell data).
std::unique_ptr<VolumeReader> arrayReader(const std::string& path, const SharedFile& file, const VtiDocument& d,
                                          const XmlArray& a, const Lattice& l) {
    const int comps = int(a.comps);
    SampleType type = SampleType::Float32;
    if (!sampleTypeOf(a.type, type)) throw Error("'" + path + "' array '" + a.name + "' has the unsupported type " + a.type);
    const std::uint64_t count = std::uint64_t(l.nodeCount()) * std::uint64_t(comps);
    const std::uint64_t need = count * sampleBytes(type);
    const std::string what = "'" + path + "' array '" + a.name + "'";
    std::string description = "VTK XML ImageData " + a.type + " array '" + a.name + "', " + a.format;

    if (a.format == "ascii") {
        // Every value takes at least two characters ("0 "), so a short text is refused before any allocation.
        if (count > (a.textEnd - a.textStart) / 2 + 1)
            throw Error(what + ": " + std::to_string(a.textEnd - a.textStart) + " characters of ASCII text cannot hold " +
                        std::to_string(count) + " values (truncated)");
        auto src = std::make_unique<AsciiNumberSource>(file, a.textStart, a.textEnd, count, what);
        return std::make_unique<ArrayReader>(path, l, comps, SampleType::Float64, hostIsBigEndian(), std::move(src),
                                             description);
    }
    const Encoding e = encodingOf(path, d);
    if (e.compressed) description += " zlib";
    std::unique_ptr<ByteSource> src;
    if (a.format == "binary") {
        Base64Stream s(file, a.textStart, a.textEnd, what);
        src = decodeBase64(s, e, need, what);
    } else if (a.format == "appended") {
        if (!d.appended) throw Error(what + " is appended but the file has no <AppendedData> section");
        if (a.offset < 0) throw Error(what + " is appended but has no valid offset attribute");
        const std::uint64_t at = appendedStart(file, d) + std::uint64_t(a.offset);
        if (at >= file->size())
            throw Error(what + ": offset " + std::to_string(a.offset) + " is past the end of the file (truncated)");
        if (d.appendedEncoding == "raw") {
            src = openRawAppended(file, at, e, need, what);
            description += " raw";
        } else if (d.appendedEncoding == "base64") {
            Base64Stream s(file, at, file->size(), what);
            src = decodeBase64(s, e, need, what);
            description += " base64";
        } else {
            throw Error("'" + path + "': unknown AppendedData encoding '" + shown(d.appendedEncoding) + "' (need raw or base64)");
        }
    } else {
        throw Error(what + ": unknown format '" + shown(a.format) + "' (need ascii, binary or appended)");
    }
    return std::make_unique<ArrayReader>(path, l, comps, type, e.bigEndian, std::move(src), description);
}

// The fluid marks of a .vti: the --mask-array by name (a point or cell array; nonzero is fluid), else VTK's own
// blanking where the file has it: vtkGhostType (hidden points, or hidden cells, whose nodes then are no fluid)
// or vtkValidPointMask (vtkProbeFilter's: 0 where the probe found no data). Null when there is none.
std::unique_ptr<VolumeReader> vtiFluid(const std::string& path, const SharedFile& file, const VtiDocument& d,
                                       const Lattice& l, const ReaderOptions& opts, std::unique_ptr<VolumeReader> v) {
    auto find = [&](const std::string& name, bool cells) -> const XmlArray* {
        for (const auto& a : d.arrays)
            if (a.name == name && (cells ? a.cell : a.point)) return &a;
        return nullptr;
    };
    const XmlArray* a = nullptr;
    FluidRule rule = FluidRule::NonZero;
    if (!opts.maskArray.empty()) {
        a = find(opts.maskArray, false);
        if (!a) a = find(opts.maskArray, true);
        if (!a) {
            std::vector<std::string> names;
            for (const auto& x : d.arrays) names.push_back(x.name + (x.cell ? " (cell)" : " (point)"));
            throw Error("'" + path + "' has no point or cell array '" + opts.maskArray + "' for --mask-array (arrays: " +
                        quotedList(names) + ")");
        }
        if (a->name == "vtkGhostType") rule = a->cell ? FluidRule::GhostCell : FluidRule::GhostPoint;
    } else if ((a = find("vtkGhostType", false))) {
        rule = FluidRule::GhostPoint;
    } else if ((a = find("vtkGhostType", true))) {
        rule = FluidRule::GhostCell;
    } else if ((a = find("vtkValidPointMask", false))) {
        rule = FluidRule::NonZero;
    } else {
        return v;
    }
    if (a->comps != 1)
        throw Error("'" + path + "' array '" + a->name + "' has " + std::to_string(a->comps) +
                    " components; a mask of fluid nodes needs 1");
    Lattice cl = l;
    if (a->cell)
        for (int k = 0; k < 3; ++k) cl.dims[k] = std::max(1, l.dims[k] - 1);
    return withFluidMask(std::move(v), arrayReader(path, file, d, *a, cl), a->cell, rule, a->name);
}

}  // namespace

std::unique_ptr<VolumeReader> openVtiVolume(const std::string& path, const ReaderOptions& opts, Shape shape) {
    auto file = openShared(path);
    VtiDocument d;
    parseXml(file, d);
    if (!d.sawRoot) throw Error("'" + path + "' is not a VTK XML file (no <VTKFile> element)");
    const Lattice l = latticeOf(path, d);
    checkLattice(path, l, 3, shape);
    const XmlArray& a = chooseArray(path, d, opts, shape);
    return vtiFluid(path, file, d, l, opts, arrayReader(path, file, d, a, l));
}

}  // namespace pv
