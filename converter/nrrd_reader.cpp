// NRRD input (detached .nhdr or attached .nrrd): strict header parsing, raw or gzip encoding, float or double.
#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "converter/array_reader.h"
#include "converter/reader_formats.h"
#include "converter/text_parse.h"
#include "converter/text_scanner.h"
#include "converter/zlib_sources.h"
#include "core/error.h"
#include "core/printable.h"

namespace pv {

namespace {

namespace fs = std::filesystem;
using namespace text;

struct NrrdHeader {
    int dimension = 0;
    std::vector<long long> sizes;
    std::string type, encoding, endian, dataFile;
    std::vector<std::string> kinds;
    std::optional<Vec3d> origin;
    std::optional<std::vector<double>> spacings;
    std::optional<std::vector<std::optional<Vec3d>>> directions;  // nullopt entries are "none"
    long long lineSkip = 0, byteSkip = 0;
    std::optional<double> time;    // "time:=T", which pvcast writes for a snapshot of a time series
    bool sawBlankLine = false;     // the header ended at a blank line, so attached data may follow
    std::uint64_t dataOffset = 0;  // just past that blank line
};

// "(x,y,z)" with optional spaces.
std::optional<Vec3d> parseVector(const std::string& text) {
    std::string s;
    for (char c : text)
        if (c != ' ' && c != '\t') s.push_back(c);
    if (s.size() < 2 || s.front() != '(' || s.back() != ')') return std::nullopt;
    s = s.substr(1, s.size() - 2);
    Vec3d v{};
    std::size_t start = 0;
    for (int a = 0; a < 3; ++a) {
        std::size_t comma = s.find(',', start);
        if ((a < 2) != (comma != std::string::npos)) return std::nullopt;
        auto x = parseDouble(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
        if (!x) return std::nullopt;
        v[std::size_t(a)] = *x;
        start = comma + 1;
    }
    return v;
}

// "none (a,b,c) (d,e,f)": vectors may contain spaces, so split on parentheses rather than words.
std::vector<std::optional<Vec3d>> parseDirections(const std::string& path, const std::string& value) {
    std::vector<std::optional<Vec3d>> out;
    std::size_t i = 0;
    const std::string bad = "'" + path + "': cannot parse 'space directions: " + shown(value) + "'";
    while ((i = value.find_first_not_of(" \t", i)) != std::string::npos) {
        if (value[i] == '(') {
            std::size_t close = value.find(')', i);
            if (close == std::string::npos) throw Error(bad);
            auto v = parseVector(value.substr(i, close - i + 1));
            if (!v) throw Error(bad);
            out.push_back(v);
            i = close + 1;
        } else if (lower(value.substr(i, 4)) == "none") {
            out.push_back(std::nullopt);
            i += 4;
        } else {
            throw Error(bad);
        }
    }
    return out;
}

void checkMagic(const std::string& path, const std::string& line) {
    if (line.size() != 8 || line.compare(0, 4, "NRRD") != 0)
        throw Error("'" + path + "' is not a NRRD file (first line is not NRRD0001..NRRD0005)");
    if (line.compare(4, 3, "000") != 0 || line[7] < '1' || line[7] > '5')
        throw Error("'" + path + "': unsupported NRRD version '" + shown(line) + "' (need NRRD0001..NRRD0005)");
}

void parseField(const std::string& path, int lineNo, const std::string& line, NrrdHeader& h) {
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos)
        throw Error("'" + path + "' line " + std::to_string(lineNo) + ": expected 'field: value', got '" + shown(line) + "'");
    if (colon + 1 < line.size() && line[colon + 1] == '=') {  // "key:=value" pairs carry no geometry; one a time
        if (lower(trim(line.substr(0, colon))) == "time") {
            double t = 0;
            const std::string v = trim(line.substr(colon + 2));
            const auto r = std::from_chars(v.data(), v.data() + v.size(), t);
            if (r.ec != std::errc() || r.ptr != v.data() + v.size() || !std::isfinite(t))
                throw Error("'" + path + "' line " + std::to_string(lineNo) + ": 'time:=" + shown(v) + "' is not a finite number");
            h.time = t;
        }
        return;
    }
    const std::string key = lower(trim(line.substr(0, colon)));
    const std::string value = trim(line.substr(colon + 1));
    auto intOf = [&](const std::string& s) {
        auto v = parseInt(s);
        if (!v) throw Error("'" + path + "': '" + shown(key + ": " + value) + "' is not an integer");
        return *v;
    };
    if (key == "dimension") {
        h.dimension = int(std::clamp(intOf(value), -1LL, 100LL));
    } else if (key == "sizes") {
        h.sizes.clear();
        for (const auto& w : words(value)) h.sizes.push_back(intOf(w));
    } else if (key == "type") {
        h.type = lower(value);
    } else if (key == "encoding") {
        h.encoding = lower(value);
    } else if (key == "endian") {
        h.endian = lower(value);
    } else if (key == "kinds") {
        h.kinds = words(lower(value));
    } else if (key == "space origin") {
        h.origin = parseVector(value);
        if (!h.origin) throw Error("'" + path + "': cannot parse 'space origin: " + shown(value) + "'");
    } else if (key == "spacings") {
        std::vector<double> s;
        for (const auto& w : words(value)) {
            auto x = parseDouble(w);
            if (!x) throw Error("'" + path + "': cannot parse 'spacings: " + shown(value) + "'");
            s.push_back(*x);
        }
        h.spacings = s;
    } else if (key == "space directions") {
        h.directions = parseDirections(path, value);
    } else if (key == "space dimension") {
        if (intOf(value) != 3) throw Error("'" + path + "': space dimension " + shown(value) + " is not supported (need 3)");
    } else if (key == "data file" || key == "datafile") {
        h.dataFile = value;
    } else if (key == "line skip" || key == "lineskip") {
        h.lineSkip = intOf(value);
    } else if (key == "byte skip" || key == "byteskip") {
        h.byteSkip = intOf(value);
    }
    // Other fields (content, space, centers, labels, units, min/max, ...) do not affect the samples.
}

NrrdHeader parseHeader(const SharedFile& file) {
    const std::string& path = file->path();
    TextScanner scan(file, 0, file->size());
    NrrdHeader h;
    std::string line;
    bool gotLine = false;
    try {
        gotLine = scan.line(line, 64);
    } catch (const Error&) {
        line = "(binary)";  // no newline in the first bytes: certainly not a NRRD magic line
        gotLine = true;
    }
    if (!gotLine) throw Error("'" + path + "' is empty, not a NRRD file");
    checkMagic(path, line);
    int lineNo = 1;
    while (scan.line(line)) {
        ++lineNo;
        if (line.empty()) {
            h.sawBlankLine = true;
            h.dataOffset = scan.position();
            break;
        }
        if (line[0] == '#') continue;
        parseField(path, lineNo, line, h);
    }
    return h;
}

// Bytes per sample; only float and double are vector-field types worth converting.
std::size_t sampleSize(const std::string& path, const NrrdHeader& h) {
    static const char* const kIntegerTypes[] = {
        "signed char", "int8", "int8_t", "uchar", "unsigned char", "uint8", "uint8_t", "short", "short int",
        "signed short", "signed short int", "int16", "int16_t", "ushort", "unsigned short", "unsigned short int",
        "uint16", "uint16_t", "int", "signed int", "int32", "int32_t", "uint", "unsigned int", "uint32", "uint32_t",
        "longlong", "long long", "long long int", "signed long long", "signed long long int", "int64", "int64_t",
        "ulonglong", "unsigned long long", "unsigned long long int", "uint64", "uint64_t", "block"};
    if (h.type.empty()) throw Error("'" + path + "' has no 'type:' line");
    if (h.type == "float") return 4;
    if (h.type == "double") return 8;
    for (const char* t : kIntegerTypes)
        if (h.type == t) throw Error("'" + path + "': unsupported NRRD type '" + shown(h.type) + "' (only float and double)");
    throw Error("'" + path + "': unknown NRRD type '" + shown(h.type) + "'");
}

// Fills dims, components, origin and spacing from the header; rejects anything not axis-aligned.
Lattice latticeOf(const std::string& path, const NrrdHeader& h, int& components) {
    if (h.dimension == 0) throw Error("'" + path + "' has no 'dimension:' line");
    if (h.dimension != 3 && h.dimension != 4)
        throw Error("'" + path + "': NRRD dimension " + std::to_string(h.dimension) +
                    " is not supported (need 3 for a scalar field, or 4 with the vector components first)");
    if (h.sizes.empty()) throw Error("'" + path + "' has no 'sizes:' line");
    const std::size_t dim = std::size_t(h.dimension), first = dim - 3;
    if (h.sizes.size() != dim)
        throw Error("'" + path + "': 'sizes:' has " + std::to_string(h.sizes.size()) + " entries but dimension is " +
                    std::to_string(h.dimension));
    for (long long s : h.sizes)
        if (s < 1 || s > INT_MAX) throw Error("'" + path + "': NRRD size " + std::to_string(s) + " is out of range");
    components = first ? int(std::min<long long>(h.sizes[0], INT_MAX)) : 1;
    if (!h.kinds.empty()) {
        if (h.kinds.size() != dim)
            throw Error("'" + path + "': 'kinds:' has " + std::to_string(h.kinds.size()) +
                        " entries but dimension is " + std::to_string(h.dimension));
        if (first && (h.kinds[0] == "domain" || h.kinds[0] == "space"))
            throw Error("'" + path + "': the first axis of a 4-D NRRD must hold the vector components, but its kind is '" +
                        shown(h.kinds[0]) + "'");
    }

    Lattice l;
    for (std::size_t a = 0; a < 3; ++a) l.dims[a] = int(h.sizes[first + a]);
    if (h.origin) l.origin = *h.origin;
    if (h.directions) {
        const auto& d = *h.directions;
        if (d.size() != dim)
            throw Error("'" + path + "': 'space directions:' has " + std::to_string(d.size()) +
                        " entries but dimension is " + std::to_string(h.dimension));
        if (first && d[0]) throw Error("'" + path + "': the vector-component axis must have space direction 'none'");
        for (std::size_t a = 0; a < 3; ++a) {
            const auto& v = d[first + a];
            if (!v) throw Error("'" + path + "': spatial axis " + std::to_string(a) + " has space direction 'none'");
            for (std::size_t b = 0; b < 3; ++b)
                if (b != a && (*v)[b] != 0)
                    throw Error("'" + path +
                                "': space directions are not axis-aligned (only diagonal directions are supported)");
            l.spacing[a] = (*v)[a];
        }
    } else if (h.spacings) {
        if (h.spacings->size() != dim)
            throw Error("'" + path + "': 'spacings:' has " + std::to_string(h.spacings->size()) +
                        " entries but dimension is " + std::to_string(h.dimension));
        for (std::size_t a = 0; a < 3; ++a) l.spacing[a] = (*h.spacings)[first + a];
    }
    return l;
}

}  // namespace

std::unique_ptr<VolumeReader> openNrrdVolume(const std::string& nhdrPath, Shape shape) {
    auto headerFile = openShared(nhdrPath);
    const NrrdHeader h = parseHeader(headerFile);

    int components = 1;
    const Lattice l = latticeOf(nhdrPath, h, components);
    const std::size_t elem = sampleSize(nhdrPath, h);
    if (h.encoding.empty()) throw Error("'" + nhdrPath + "' has no 'encoding:' line");
    const bool gzip = h.encoding == "gzip" || h.encoding == "gz";
    if (h.encoding != "raw" && !gzip)
        throw Error("'" + nhdrPath + "': unsupported NRRD encoding '" + shown(h.encoding) + "' (only raw and gzip)");
    if (h.endian.empty()) throw Error("'" + nhdrPath + "' has no 'endian:' line (required for " + shown(h.type) + ")");
    if (h.endian != "little" && h.endian != "big")
        throw Error("'" + nhdrPath + "': unknown endian '" + shown(h.endian) + "' (need little or big)");
    if (h.lineSkip < 0 || h.byteSkip < -1)
        throw Error("'" + nhdrPath + "': line skip must be >= 0 and byte skip >= -1");
    if (gzip && h.byteSkip == -1)
        throw Error("'" + nhdrPath + "': 'byte skip: -1' is only meaningful with raw encoding");
    checkLattice(nhdrPath, l, components, shape);

    // Detached data lives in its own file, named relative to the header's directory; attached data
    // follows the header's blank line in the same file.
    SharedFile dataFile = headerFile;
    std::uint64_t offset = 0;
    if (!h.dataFile.empty()) {
        const auto w = words(h.dataFile);
        if (h.dataFile == "LIST" || (w.size() >= 4 && w[0].find('%') != std::string::npos))
            throw Error("'" + nhdrPath + "': multi-file data ('data file: " + shown(h.dataFile) + "') is not supported");
        fs::path p(h.dataFile);
        if (p.is_relative()) p = fs::path(nhdrPath).parent_path() / p;
        dataFile = openShared(p.string());
    } else if (!h.sawBlankLine) {
        throw Error("'" + nhdrPath + "' has no 'data file:' line and no attached data after a blank line");
    } else {
        offset = h.dataOffset;
    }
    const std::string& dataPath = dataFile->path();
    if (h.lineSkip > 0) {
        TextScanner scan(dataFile, offset, dataFile->size());
        for (long long n = 0; n < h.lineSkip; ++n) {
            if (scan.atEnd())
                throw Error("'" + dataPath + "' ends before the " + std::to_string(h.lineSkip) + " lines to skip");
            scan.skipLine();
        }
        offset = scan.position();
    }

    const std::uint64_t need = std::uint64_t(l.nodeCount()) * std::uint64_t(components) * elem;
    const std::uint64_t fileSize = dataFile->size();
    std::uint64_t have = fileSize >= offset ? fileSize - offset : 0;
    std::string sizes;
    for (long long s : h.sizes) sizes += (sizes.empty() ? "" : " ") + std::to_string(s);
    const std::string what = "'" + nhdrPath + "' (sizes " + sizes + ", type " + h.type + ")";
    const SampleType type = elem == 8 ? SampleType::Float64 : SampleType::Float32;
    const std::string description = "NRRD " + h.type + " " + h.endian + "-endian " + (gzip ? "gzip" : "raw");
    std::unique_ptr<ByteSource> source;
    if (gzip) {
        const std::uint64_t skip = std::uint64_t(h.byteSkip);
        if (need + skip > ZlibBlockSource::maxInflated(have))
            throw Error("'" + dataPath + "' has " + std::to_string(have) + " bytes of gzip data, which cannot hold the " +
                        std::to_string(need) + " bytes " + what + " needs (truncated)");
        source = std::make_unique<InflateSource>(dataFile, offset, skip, need, "'" + dataPath + "'");
    } else {
        if (h.byteSkip == -1 && have >= need) {
            offset = fileSize - need;  // "byte skip: -1" means the data is the last `need` bytes
            have = need;
        } else if (h.byteSkip > 0) {
            offset += std::uint64_t(h.byteSkip);
            have = have >= std::uint64_t(h.byteSkip) ? have - std::uint64_t(h.byteSkip) : 0;
        }
        if (have != need)
            throw Error("'" + dataPath + "' has " + std::to_string(have) + " bytes of data but " + what + " needs " +
                        std::to_string(need) + " (" + sizeVerdict(have, need) + ")");
        source = std::make_unique<FileRangeSource>(dataFile, offset, need);
    }
    auto reader = std::make_unique<ArrayReader>(nhdrPath, l, components, type, h.endian == "big", std::move(source),
                                                description);
    if (h.time) reader->setTime(*h.time);
    return reader;
}

}  // namespace pv
