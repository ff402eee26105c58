// Legacy VTK input (.vtk): STRUCTURED_POINTS, ASCII or BINARY (big-endian), point arrays by name.
#include <cctype>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "converter/array_reader.h"
#include "converter/ascii_source.h"
#include "converter/reader_formats.h"
#include "converter/text_parse.h"
#include "converter/text_scanner.h"
#include "core/error.h"
#include "core/printable.h"

namespace pv {

namespace {

using namespace text;

struct LegacyArray {
    std::string name, type;  // type as written, lower case: "float", "double", "int", ...
    int comps = 0;
    bool point = false;       // belongs to POINT_DATA
    bool selectable = false;  // a float/double array that can be the velocity
    std::uint64_t start = 0;  // BINARY: first data byte; ASCII: where the numbers begin
};

// Bytes per value in BINARY files (vtkDataWriter writes vtkIdType as 32-bit int); 0 for types we cannot skip.
std::uint64_t binaryBytes(const std::string& t) {
    if (t == "unsigned_char" || t == "char" || t == "signed_char") return 1;
    if (t == "short" || t == "unsigned_short") return 2;
    if (t == "int" || t == "unsigned_int" || t == "float" || t == "vtkidtype") return 4;
    if (t == "long" || t == "unsigned_long" || t == "double" || t == "vtktypeint64" || t == "vtktypeuint64") return 8;
    return 0;
}

// VTK legacy names escape spaces and other special characters as %XX.
std::string unescape(const std::string& s) {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
            std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
            out.push_back(char(std::stoi(s.substr(i + 1, 2), nullptr, 16)));
            i += 2;
        } else {
            out.push_back(s[i]);
        }
    }
    return out;
}

class LegacyParser {
public:
    explicit LegacyParser(SharedFile file) : file_(std::move(file)), scan_(file_, 0, file_->size()) {}

    void parse();

    SharedFile file_;
    TextScanner scan_;
    bool binary_ = false;
    bool haveDims_ = false;
    Lattice lattice_;
    std::vector<LegacyArray> arrays_;

private:
    enum class Section { None, Point, Cell };

    [[noreturn]] void fail(const std::string& msg) const { throw Error("'" + file_->path() + "': " + msg); }
    std::string word(const char* what);
    long long integer(const char* what);
    double number(const char* what);
    // Records an array whose data starts at the scanner and steps over that data.
    void array(const std::string& name, const std::string& type, long long comps, long long tuples, bool selectable);
    void skipMetadata();
    void skipValues(std::uint64_t count, std::uint64_t bytesEach, const std::string& name);

    Section section_ = Section::None;
    long long sectionTuples_ = 0;
};

std::string LegacyParser::word(const char* what) {
    std::string w;
    if (!scan_.word(w, 1024)) fail(std::string("file ends where ") + what + " was expected (truncated)");
    return w;
}

long long LegacyParser::integer(const char* what) {
    const std::string w = word(what);
    auto v = parseInt(w);
    if (!v) fail(std::string("expected ") + what + ", got '" + shown(w) + "'");
    return *v;
}

double LegacyParser::number(const char* what) {
    const std::string w = word(what);
    auto v = parseDouble(w);
    if (!v) fail(std::string("expected ") + what + ", got '" + shown(w) + "'");
    return *v;
}

void LegacyParser::skipMetadata() {
    // Component names and information keys, up to a blank line; nothing that changes the samples.
    scan_.skipLine();
    std::string line;
    for (std::size_t n = 0; scan_.line(line) && !trim(line).empty(); ++n)
        if (n > 100000) fail("METADATA block does not end");
}

void LegacyParser::skipValues(std::uint64_t count, std::uint64_t bytesEach, const std::string& name) {
    if (binary_) {
        // bytesEach == 0 marks VTK's packed "bit" type: one bit per value.
        const std::uint64_t bytes = bytesEach ? count * bytesEach : (count + 7) / 8;
        const std::uint64_t at = scan_.position();
        if (at > file_->size() || bytes > file_->size() - at)
            fail("array '" + name + "' needs " + std::to_string(bytes) + " bytes at offset " + std::to_string(at) +
                 " but the file has " + std::to_string(file_->size()) + " (truncated)");
        scan_.seek(at + bytes);
        return;
    }
    std::string w;
    for (std::uint64_t i = 0; i < count; ++i)
        if (!scan_.word(w, 512))
            fail("array '" + name + "' ends after " + std::to_string(i) + " of " + std::to_string(count) +
                 " values (truncated)");
}

void LegacyParser::array(const std::string& name, const std::string& type, long long comps, long long tuples,
                         bool selectable) {
    if (comps < 1 || comps > 1024 || tuples < 0)
        fail("array '" + name + "' has " + std::to_string(comps) + " components and " + std::to_string(tuples) +
             " tuples");
    // Every value takes at least a bit of the file, so a count beyond 8 bits per byte is a lying header.
    const std::uint64_t count = std::uint64_t(comps) * std::uint64_t(tuples);
    if (std::uint64_t(tuples) > 8 * file_->size() || count > 8 * file_->size() + 8)
        fail("array '" + name + "' claims " + std::to_string(count) + " values, more than the file can hold (truncated)");
    std::uint64_t each = binaryBytes(type);
    if (each == 0 && type != "bit") fail("cannot read VTK array '" + shown(name) + "' of type '" + shown(type) + "'");
    if (binary_) scan_.skipLine();  // binary data starts after the header line's newline
    LegacyArray a;
    a.name = unescape(name);
    a.type = type;
    a.comps = int(comps);
    a.point = section_ == Section::Point;
    a.selectable = selectable && a.point && (type == "float" || type == "double");
    a.start = scan_.position();
    arrays_.push_back(a);
    skipValues(count, each, a.name);
}

void LegacyParser::parse() {
    const std::string& path = file_->path();
    std::string line;
    if (!scan_.line(line, 256) || lower(line).rfind("# vtk datafile version", 0) != 0)
        throw Error("'" + path + "' is not a legacy VTK file (no '# vtk DataFile Version' line)");
    if (!scan_.line(line, 1024)) fail("file ends after the first line (truncated)");  // the title
    if (!scan_.line(line, 256)) fail("file ends before the ASCII/BINARY line (truncated)");
    const std::string format = lower(trim(line));
    if (format != "ascii" && format != "binary") fail("third line must be ASCII or BINARY, got '" + shown(trim(line)) + "'");
    binary_ = format == "binary";

    bool sawDataset = false;
    std::string key;
    while (scan_.word(key, 1024)) {
        const std::string k = lower(key);
        if (k == "dataset") {
            const std::string kind = word("a dataset type");
            if (lower(kind) != "structured_points")
                fail("unsupported VTK dataset '" + shown(kind) + "' (only STRUCTURED_POINTS)");
            sawDataset = true;
        } else if (!sawDataset) {
            fail("expected 'DATASET STRUCTURED_POINTS', got '" + shown(key) + "'");
        } else if (k == "dimensions") {
            for (int a = 0; a < 3; ++a) {
                const long long d = integer("DIMENSIONS values");
                if (d < 1 || d > std::numeric_limits<int>::max())
                    fail("DIMENSIONS value " + std::to_string(d) + " is out of range (must be positive)");
                lattice_.dims[std::size_t(a)] = int(d);
            }
            haveDims_ = true;
        } else if (k == "origin") {
            for (int a = 0; a < 3; ++a) lattice_.origin[std::size_t(a)] = number("ORIGIN values");
        } else if (k == "spacing" || k == "aspect_ratio") {
            for (int a = 0; a < 3; ++a) lattice_.spacing[std::size_t(a)] = number("SPACING values");
        } else if (k == "point_data" || k == "cell_data") {
            sectionTuples_ = integer("a tuple count");
            section_ = k == "point_data" ? Section::Point : Section::Cell;
            if (section_ == Section::Point) {
                if (!haveDims_) fail("POINT_DATA comes before DIMENSIONS");
                if (sectionTuples_ < 0 || std::uint64_t(sectionTuples_) != lattice_.nodeCount())
                    fail("POINT_DATA " + std::to_string(sectionTuples_) + " does not match DIMENSIONS " +
                         dimsText(lattice_.dims));
            }
        } else if (k == "field") {
            word("a field data name");
            const long long n = integer("the number of field arrays");
            if (n < 0 || n > 100000) fail("FIELD claims " + std::to_string(n) + " arrays");
            for (long long i = 0; i < n; ++i) {
                std::string name = word("a field array name");
                while (lower(name) == "metadata") {
                    skipMetadata();
                    name = word("a field array name");
                }
                if (name == "NULL_ARRAY") continue;
                const long long comps = integer("a component count");
                const long long tuples = integer("a tuple count");
                const std::string type = lower(word("a data type"));
                array(name, type, comps, tuples, true);
            }
        } else if (section_ == Section::None) {
            fail("unsupported VTK keyword '" + shown(key) + "' before POINT_DATA or CELL_DATA");
        } else if (k == "scalars") {
            const std::string name = word("a scalars name"), type = lower(word("a data type"));
            std::string next = word("LOOKUP_TABLE");
            long long comps = 1;
            if (lower(next) != "lookup_table") {
                auto c = parseInt(next);
                if (!c) fail("expected a component count or LOOKUP_TABLE after SCALARS, got '" + shown(next) + "'");
                comps = *c;
                next = word("LOOKUP_TABLE");
            }
            if (lower(next) != "lookup_table") fail("SCALARS '" + name + "' lacks its LOOKUP_TABLE line");
            word("a lookup table name");
            array(name, type, comps, sectionTuples_, true);
        } else if (k == "vectors" || k == "normals") {
            const std::string name = word("an array name"), type = lower(word("a data type"));
            array(name, type, 3, sectionTuples_, true);
        } else if (k == "tensors" || k == "tensors6") {
            const std::string name = word("an array name"), type = lower(word("a data type"));
            array(name, type, k == "tensors" ? 9 : 6, sectionTuples_, true);
        } else if (k == "texture_coordinates") {
            const std::string name = word("an array name");
            const long long dim = integer("a texture dimension");
            array(name, lower(word("a data type")), dim, sectionTuples_, true);
        } else if (k == "global_ids" || k == "pedigree_ids") {
            const std::string name = word("an array name"), type = lower(word("a data type"));
            array(name, type, 1, sectionTuples_, false);
        } else if (k == "color_scalars") {
            const std::string name = word("an array name");
            const long long n = integer("a value count");
            array(name, binary_ ? "unsigned_char" : "float", n, sectionTuples_, false);
        } else if (k == "lookup_table") {
            const std::string name = word("a lookup table name");
            const long long n = integer("a lookup table size");
            array(name, binary_ ? "unsigned_char" : "float", 4, n, false);
        } else if (k == "metadata") {
            skipMetadata();
        } else {
            fail("unsupported VTK keyword '" + shown(key) + "'");
        }
    }
    if (!sawDataset) fail("no DATASET line");
    if (!haveDims_) fail("no DIMENSIONS line");
}

}  // namespace

std::unique_ptr<VolumeReader> openVtkLegacyVolume(const std::string& path, const ReaderOptions& opts, Shape shape) {
    LegacyParser p(openShared(path));
    p.parse();
    Lattice l = p.lattice_;
    checkLattice(path, l, 3, shape);

    std::vector<std::string> names;
    for (const auto& a : p.arrays_)
        if (a.point) names.push_back(a.name + " (" + std::to_string(a.comps) + " x " + a.type + ")");
    const LegacyArray* chosen = nullptr;
    if (!opts.array.empty()) {
        for (const auto& a : p.arrays_)
            if (a.point && a.name == opts.array && !chosen) chosen = &a;
        if (!chosen) throw Error("'" + path + "' has no point array '" + opts.array + "' (point arrays: " + quotedList(names) + ")");
        if (!chosen->selectable || !(chosen->comps == 3 || (shape == Shape::Frame && chosen->comps == 2)))
            throw Error("'" + path + "': point array '" + opts.array + "' has " + std::to_string(chosen->comps) +
                        " components of type " + chosen->type + "; need " + (shape == Shape::Frame ? "2 or 3" : "3") +
                        " of float or double");
    } else {
        std::vector<const LegacyArray*> fit;
        for (const auto& a : p.arrays_)
            if (a.selectable && defaultComponents(a.comps, shape)) fit.push_back(&a);
        if (fit.empty())
            throw Error("'" + path + "' has no 3-component float or double point array (point arrays: " +
                        quotedList(names) + ")");
        if (fit.size() > 1) {
            std::vector<std::string> fitNames;
            for (const auto* a : fit) fitNames.push_back(a->name);
            throw Error("'" + path + "' has several vector point arrays (" + quotedList(fitNames) +
                        "); pick one with --array");
        }
        chosen = fit[0];
    }

    const std::uint64_t count = std::uint64_t(l.nodeCount()) * std::uint64_t(chosen->comps);
    const std::string what = "'" + path + "' array '" + chosen->name + "'";
    const std::string description = std::string("legacy VTK ") + (p.binary_ ? "BINARY" : "ASCII") + " " + chosen->type +
                                    " array '" + chosen->name + "'";
    if (p.binary_) {
        const SampleType type = chosen->type == "double" ? SampleType::Float64 : SampleType::Float32;
        const std::uint64_t bytes = count * sampleBytes(type);
        return std::make_unique<ArrayReader>(path, l, chosen->comps, type, true,
                                             std::make_unique<FileRangeSource>(p.file_, chosen->start, bytes),
                                             description);
    }
    return std::make_unique<ArrayReader>(
        path, l, chosen->comps, SampleType::Float64, hostIsBigEndian(),
        std::make_unique<AsciiNumberSource>(p.file_, chosen->start, p.file_->size(), count, what), description);
}

}  // namespace pv
