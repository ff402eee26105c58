// Raw and NRRD field I/O: strict header parsing, exact size checks, byte-order handling, atomic writes.
#include "core/field_io.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"

namespace pv {

namespace {

namespace fs = std::filesystem;

// ---- shared helpers ---------------------------------------------------------------------------

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};
using InFile = std::unique_ptr<std::FILE, FileCloser>;

bool hostIsLittle() {
    const std::uint16_t one = 1;
    unsigned char first;
    std::memcpy(&first, &one, 1);
    return first == 1;
}

void swapEach(unsigned char* bytes, std::size_t elemSize, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) std::reverse(bytes + i * elemSize, bytes + (i + 1) * elemSize);
}

std::string dimsText(const Dims& d) {
    return std::to_string(d[0]) + " " + std::to_string(d[1]) + " " + std::to_string(d[2]);
}

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string trim(const std::string& s) {
    std::size_t b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return "";
    return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> words(const std::string& s) {
    std::vector<std::string> out;
    std::size_t i = 0;
    while ((i = s.find_first_not_of(" \t\r", i)) != std::string::npos) {
        std::size_t e = s.find_first_of(" \t\r", i);
        out.push_back(s.substr(i, e - i));
        i = e;
    }
    return out;
}

// Locale-independent number formatting and parsing, so headers round-trip exactly everywhere.
std::string numberText(double v) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

std::optional<double> parseDouble(std::string s) {
    s = trim(s);
    if (!s.empty() && s[0] == '+') s.erase(0, 1);
    double v = 0;
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
    return v;
}

std::optional<long long> parseInt(const std::string& s) {
    long long v = 0;
    auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
    return v;
}

// Opens a regular file for reading and reports its size.
InFile openInput(const std::string& path, std::size_t& size) {
    InFile f(std::fopen(path.c_str(), "rb"));
    if (!f) throw Error("cannot open '" + path + "': " + std::strerror(errno));
    struct stat st {};
    if (::fstat(::fileno(f.get()), &st) != 0) throw Error("cannot open '" + path + "': " + std::strerror(errno));
    // fopen happily opens a directory; say so here rather than fail later with a confusing read error.
    if (!S_ISREG(st.st_mode)) throw Error("cannot open '" + path + "': not a regular file");
    size = std::size_t(st.st_size);
    return f;
}

[[noreturn]] void readFailed(std::FILE* f, const std::string& path) {
    if (std::ferror(f)) throw Error("cannot read '" + path + "': " + std::strerror(errno ? errno : EIO));
    throw Error("cannot read '" + path + "': unexpected end of file");
}

// Reads out.size() samples stored as float32 (or float64) in the given byte order.
void readSamples(std::FILE* f, const std::string& path, std::vector<float>& out, bool isDouble, bool bigEndian) {
    const bool swap = bigEndian == hostIsLittle();
    errno = 0;
    if (!isDouble) {
        if (std::fread(out.data(), sizeof(float), out.size(), f) != out.size()) readFailed(f, path);
        if (swap) swapEach(reinterpret_cast<unsigned char*>(out.data()), sizeof(float), out.size());
        return;
    }
    // Doubles go through a bounded buffer so a big field never needs its double-sized copy in memory.
    std::vector<double> chunk(std::size_t(1) << 16);
    for (std::size_t done = 0; done < out.size();) {
        std::size_t n = std::min(chunk.size(), out.size() - done);
        if (std::fread(chunk.data(), sizeof(double), n, f) != n) readFailed(f, path);
        if (swap) swapEach(reinterpret_cast<unsigned char*>(chunk.data()), sizeof(double), n);
        for (std::size_t i = 0; i < n; ++i) out[done + i] = float(chunk[i]);
        done += n;
    }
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
                    dimsText(g.dims()) + " with " + std::to_string(g.components) + " components need " +
                    std::to_string(need));
}

std::string sizeVerdict(std::size_t have, std::size_t need) { return have < need ? "truncated" : "too long"; }

// ---- NRRD header ------------------------------------------------------------------------------

struct NrrdHeader {
    int dimension = 0;
    std::vector<long long> sizes;
    std::string type, encoding, endian, dataFile;
    std::vector<std::string> kinds;
    std::optional<Vec3d> origin;
    std::optional<std::vector<double>> spacings;
    std::optional<std::vector<std::optional<Vec3d>>> directions;  // nullopt entries are "none"
    long long lineSkip = 0, byteSkip = 0;
    bool sawBlankLine = false;  // the header ended at a blank line, so attached data may follow
};

// Reads one line (without the newline); false at end of file with nothing read.
bool readLine(std::FILE* f, const std::string& path, std::string& line) {
    line.clear();
    int c;
    while ((c = std::getc(f)) != EOF && c != '\n') {
        // A header line this long means we are reading binary data, not a header.
        if (line.size() > (1 << 16)) throw Error("'" + path + "': NRRD header line longer than 64 KiB");
        line.push_back(char(c));
    }
    if (c == EOF && std::ferror(f)) readFailed(f, path);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return c != EOF || !line.empty();
}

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
    const std::string bad = "'" + path + "': cannot parse 'space directions: " + value + "'";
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
        throw Error("'" + path + "': unsupported NRRD version '" + line + "' (need NRRD0001..NRRD0005)");
}

void parseField(const std::string& path, int lineNo, const std::string& line, NrrdHeader& h) {
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos)
        throw Error("'" + path + "' line " + std::to_string(lineNo) + ": expected 'field: value', got '" + line + "'");
    if (colon + 1 < line.size() && line[colon + 1] == '=') return;  // "key:=value" pairs carry no geometry
    const std::string key = lower(trim(line.substr(0, colon)));
    const std::string value = trim(line.substr(colon + 1));
    auto intOf = [&](const std::string& s) {
        auto v = parseInt(s);
        if (!v) throw Error("'" + path + "': '" + key + ": " + value + "' is not an integer");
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
        if (!h.origin) throw Error("'" + path + "': cannot parse 'space origin: " + value + "'");
    } else if (key == "spacings") {
        std::vector<double> s;
        for (const auto& w : words(value)) {
            auto x = parseDouble(w);
            if (!x) throw Error("'" + path + "': cannot parse 'spacings: " + value + "'");
            s.push_back(*x);
        }
        h.spacings = s;
    } else if (key == "space directions") {
        h.directions = parseDirections(path, value);
    } else if (key == "space dimension") {
        if (intOf(value) != 3) throw Error("'" + path + "': space dimension " + value + " is not supported (need 3)");
    } else if (key == "data file" || key == "datafile") {
        h.dataFile = value;
    } else if (key == "line skip" || key == "lineskip") {
        h.lineSkip = intOf(value);
    } else if (key == "byte skip" || key == "byteskip") {
        h.byteSkip = intOf(value);
    }
    // Other fields (content, space, centers, labels, units, min/max, ...) do not affect the samples.
}

NrrdHeader parseHeader(std::FILE* f, const std::string& path) {
    NrrdHeader h;
    std::string line;
    if (!readLine(f, path, line)) throw Error("'" + path + "' is empty, not a NRRD file");
    checkMagic(path, line);
    for (int lineNo = 2; readLine(f, path, line); ++lineNo) {
        if (line.empty()) {
            h.sawBlankLine = true;
            break;
        }
        if (line[0] == '#') continue;
        parseField(path, lineNo, line, h);
    }
    return h;
}

const char* const kIntegerTypes[] = {
    "signed char", "int8", "int8_t", "uchar", "unsigned char", "uint8", "uint8_t", "short", "short int",
    "signed short", "signed short int", "int16", "int16_t", "ushort", "unsigned short", "unsigned short int",
    "uint16", "uint16_t", "int", "signed int", "int32", "int32_t", "uint", "unsigned int", "uint32", "uint32_t",
    "longlong", "long long", "long long int", "signed long long", "signed long long int", "int64", "int64_t",
    "ulonglong", "unsigned long long", "unsigned long long int", "uint64", "uint64_t", "block"};

// Returns the size of one sample in bytes (4 or 8).
std::size_t sampleSize(const std::string& path, const NrrdHeader& h) {
    if (h.type.empty()) throw Error("'" + path + "' has no 'type:' line");
    if (h.type == "float") return 4;
    if (h.type == "double") return 8;
    for (const char* t : kIntegerTypes)
        if (h.type == t) throw Error("'" + path + "': unsupported NRRD type '" + h.type + "' (only float and double)");
    throw Error("'" + path + "': unknown NRRD type '" + h.type + "'");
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
    components = first ? int(h.sizes[0]) : 1;
    if (!h.kinds.empty()) {
        if (h.kinds.size() != dim)
            throw Error("'" + path + "': 'kinds:' has " + std::to_string(h.kinds.size()) +
                        " entries but dimension is " + std::to_string(h.dimension));
        if (first && (h.kinds[0] == "domain" || h.kinds[0] == "space"))
            throw Error("'" + path + "': the first axis of a 4-D NRRD must hold the vector components, but its kind is '" +
                        h.kinds[0] + "'");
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
    for (std::size_t a = 0; a < 3; ++a) {
        if (!(std::isfinite(l.spacing[a]) && l.spacing[a] > 0))
            throw Error("'" + path + "': spacing along axis " + std::to_string(a) + " is " + numberText(l.spacing[a]) +
                        "; it must be positive and finite");
        if (!std::isfinite(l.origin[a])) throw Error("'" + path + "': space origin is not finite");
    }
    return l;
}

// Skips `lines` newline-terminated lines (the NRRD "line skip" field).
void skipLines(std::FILE* f, const std::string& path, long long lines) {
    for (long long n = 0; n < lines;) {
        int c = std::getc(f);
        if (c == EOF) readFailed(f, path);
        n += c == '\n';
    }
}

std::string headerText(const Grid& g) {
    const Lattice& l = g.lattice;
    const bool vec = g.components > 1;
    std::string h = "NRRD0004\n# pvcast field\ntype: float\n";
    h += std::string("dimension: ") + (vec ? "4" : "3") + "\nspace dimension: 3\nsizes:";
    if (vec) h += " " + std::to_string(g.components);
    h += " " + dimsText(l.dims) + "\nkinds: " + (vec ? "vector " : "") + "domain domain domain\n";
    h += "encoding: raw\nendian: little\nspace origin: (" + numberText(l.origin[0]) + "," + numberText(l.origin[1]) +
         "," + numberText(l.origin[2]) + ")\nspace directions:" + (vec ? " none" : "");
    const std::string s0 = numberText(l.spacing[0]), s1 = numberText(l.spacing[1]), s2 = numberText(l.spacing[2]);
    h += " (" + s0 + ",0,0) (0," + s1 + ",0) (0,0," + s2 + ")\n";
    return h;
}

std::string extensionOf(const std::string& path) { return lower(fs::path(path).extension().string()); }

}  // namespace

// ---- public API -------------------------------------------------------------------------------

Grid readRaw(const std::string& path, const RawOptions& opts) {
    if (!opts.haveDims) throw Error("raw input '" + path + "' needs --dims NX NY NZ");
    if (opts.components < 1)
        throw Error("raw input '" + path + "': components must be at least 1, got " + std::to_string(opts.components));
    checkDims(opts.dims, opts.components);
    std::size_t have = 0;
    InFile f = openInput(path, have);
    Lattice l{opts.dims, opts.origin, opts.spacing};
    const std::size_t need = l.nodeCount() * std::size_t(opts.components) * sizeof(float);
    if (have != need)
        throw Error("'" + path + "' has " + std::to_string(have) + " bytes but dims " + dimsText(opts.dims) + " with " +
                    std::to_string(opts.components) + " float32 components need " + std::to_string(need) + " (" +
                    sizeVerdict(have, need) + ")");
    Grid g(l, opts.components);
    readSamples(f.get(), path, g.data, false, false);
    return g;
}

Grid readNrrd(const std::string& nhdrPath) {
    std::size_t headerFileSize = 0;
    InFile hf = openInput(nhdrPath, headerFileSize);
    const NrrdHeader h = parseHeader(hf.get(), nhdrPath);

    int components = 1;
    const Lattice l = latticeOf(nhdrPath, h, components);
    const std::size_t elem = sampleSize(nhdrPath, h);
    if (h.encoding.empty()) throw Error("'" + nhdrPath + "' has no 'encoding:' line");
    if (h.encoding != "raw")
        throw Error("'" + nhdrPath + "': unsupported NRRD encoding '" + h.encoding + "' (only raw)");
    if (h.endian.empty()) throw Error("'" + nhdrPath + "' has no 'endian:' line (required for " + h.type + ")");
    if (h.endian != "little" && h.endian != "big")
        throw Error("'" + nhdrPath + "': unknown endian '" + h.endian + "' (need little or big)");
    if (h.lineSkip < 0 || h.byteSkip < -1)
        throw Error("'" + nhdrPath + "': line skip must be >= 0 and byte skip >= -1");
    checkDims(l.dims, components);

    // Detached data lives in its own file, named relative to the header's directory; attached data
    // follows the header's blank line in the same file.
    InFile df;
    std::string dataPath = nhdrPath;
    std::size_t fileSize = headerFileSize;
    std::size_t offset = 0;
    if (!h.dataFile.empty()) {
        const auto w = words(h.dataFile);
        if (h.dataFile == "LIST" || (w.size() >= 4 && w[0].find('%') != std::string::npos))
            throw Error("'" + nhdrPath + "': multi-file data ('data file: " + h.dataFile + "') is not supported");
        fs::path p(h.dataFile);
        if (p.is_relative()) p = fs::path(nhdrPath).parent_path() / p;
        dataPath = p.string();
        df = openInput(dataPath, fileSize);
    } else if (!h.sawBlankLine) {
        throw Error("'" + nhdrPath + "' has no 'data file:' line and no attached data after a blank line");
    } else {
        offset = std::size_t(std::ftell(hf.get()));
    }
    std::FILE* f = df ? df.get() : hf.get();
    if (std::fseek(f, long(offset), SEEK_SET) != 0) readFailed(f, dataPath);
    skipLines(f, dataPath, h.lineSkip);
    offset = std::size_t(std::ftell(f));

    const std::size_t need = l.nodeCount() * std::size_t(components) * elem;
    std::size_t have = fileSize >= offset ? fileSize - offset : 0;
    if (h.byteSkip == -1 && have >= need) {
        offset = fileSize - need;  // "byte skip: -1" means the data is the last `need` bytes
        have = need;
    } else if (h.byteSkip > 0) {
        offset += std::size_t(h.byteSkip);
        have = have >= std::size_t(h.byteSkip) ? have - std::size_t(h.byteSkip) : 0;
    }
    if (have != need) {
        std::string sizes;
        for (long long s : h.sizes) sizes += (sizes.empty() ? "" : " ") + std::to_string(s);
        throw Error("'" + dataPath + "' has " + std::to_string(have) + " bytes of data but '" + nhdrPath +
                    "' (sizes " + sizes + ", type " + h.type + ") needs " + std::to_string(need) + " (" +
                    sizeVerdict(have, need) + ")");
    }
    if (std::fseek(f, long(offset), SEEK_SET) != 0) readFailed(f, dataPath);

    Grid g(l, components);
    readSamples(f, dataPath, g.data, elem == 8, h.endian == "big");
    return g;
}

void writeNrrd(const std::string& nhdrPath, const Grid& g) {
    checkGridSize(nhdrPath, g);
    std::string header = headerText(g);
    if (extensionOf(nhdrPath) == ".nrrd") {
        header += "\n";  // the blank line that separates an attached header from its data
        AtomicFile out(nhdrPath);
        out.write(header.data(), header.size());
        writeSamples(out, g.data);
        out.commit();
        return;
    }
    const fs::path hp(nhdrPath);
    const std::string dataName = hp.stem().string() + ".raw";
    const fs::path dataPath = hp.parent_path() / dataName;
    if (dataPath == hp)
        throw Error("cannot write '" + nhdrPath + "': header and data file would both be named '" + dataName +
                    "'; use a .nhdr or .nrrd extension");
    // Data first, so a header on disk never names a data file that is not there yet.
    writeRaw(dataPath.string(), g);
    header += "data file: " + dataName + "\n";
    writeFileAtomically(nhdrPath, header);
}

void writeRaw(const std::string& path, const Grid& g) {
    checkGridSize(path, g);
    AtomicFile out(path);
    writeSamples(out, g.data);
    out.commit();
}

Grid readField(const std::string& path, const RawOptions& opts) {
    const std::string ext = extensionOf(path);
    Grid g = (ext == ".nhdr" || ext == ".nrrd") ? readNrrd(path) : readRaw(path, opts);
    if (std::size_t bad = countNonFinite(g))
        throw Error("'" + path + "' contains " + std::to_string(bad) + " NaN/Inf values; refusing");
    return g;
}

}  // namespace pv
