// Headerless raw input: float32 or float64, either byte order, dims from the command line, read with pread.
#include <memory>

#include "converter/array_reader.h"
#include "converter/reader_formats.h"
#include "converter/text_parse.h"
#include "core/error.h"

namespace pv {

std::unique_ptr<VolumeReader> openRawVolume(const std::string& path, const ReaderOptions& opts, Shape shape) {
    if (!opts.haveDims) throw Error("raw input '" + path + "' needs --dims NX NY NZ");
    const Lattice l{opts.dims, opts.origin, opts.spacing};
    checkLattice(path, l, opts.components, shape);
    auto file = openShared(path);
    const SampleType type = opts.rawType == ReaderOptions::Type::Float64 ? SampleType::Float64 : SampleType::Float32;
    const char* typeName = type == SampleType::Float64 ? "float64" : "float32";
    const std::uint64_t need = std::uint64_t(l.nodeCount()) * std::uint64_t(opts.components) * sampleBytes(type);
    // Exact: a size off by anything means the dims, the type or the component count are wrong.
    if (file->size() != need)
        throw Error("'" + path + "' has " + std::to_string(file->size()) + " bytes but dims " + text::dimsText(l.dims) +
                    " with " + std::to_string(opts.components) + " " + typeName + " components need " +
                    std::to_string(need) + " (" + text::sizeVerdict(file->size(), need) + ")");
    const std::string description =
        "raw " + std::string(typeName) + (opts.bigEndian ? " big-endian" : " little-endian");
    return std::make_unique<ArrayReader>(path, l, opts.components, type, opts.bigEndian,
                                         std::make_unique<FileRangeSource>(file, 0, need), description);
}

}  // namespace pv
