// Slice reads of stored sample arrays: byte-swap and narrow in bounded chunks, straight copy when possible.
#include "converter/array_reader.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>

#include "core/error.h"

namespace pv {

float narrowToFloat(double d) {
    if (d > double(std::numeric_limits<float>::max())) return std::numeric_limits<float>::infinity();
    if (d < -double(std::numeric_limits<float>::max())) return -std::numeric_limits<float>::infinity();
    return float(d);
}

bool hostIsBigEndian() {
    const std::uint16_t one = 1;
    unsigned char first;
    std::memcpy(&first, &one, 1);
    return first == 0;
}

ArrayReader::ArrayReader(const std::string& path, const Lattice& lattice, int components, SampleType type, bool bigEndian,
                         std::unique_ptr<ByteSource> source, std::string description)
    : type_(type), swap_(bigEndian != hostIsBigEndian()), source_(std::move(source)) {
    lattice_ = lattice;
    components_ = components;
    description_ = std::move(description);
    path_ = path;
    const std::uint64_t need = std::uint64_t(lattice.nodeCount()) * std::uint64_t(components) * sampleBytes(type);
    if (source_->size() < need)
        throw Error("'" + path_ + "': " + description_ + " holds " + std::to_string(source_->size()) + " bytes but needs " +
                    std::to_string(need) + " (truncated)");
}

void ArrayReader::readSlices(int k0, int k1, float* out) {
    checkSliceRange(k0, k1);
    const std::size_t perSlice = std::size_t(lattice_.dims[0]) * std::size_t(lattice_.dims[1]) * std::size_t(components_);
    const std::size_t values = perSlice * std::size_t(k1 - k0);
    const std::size_t elem = sampleBytes(type_);
    std::uint64_t offset = std::uint64_t(k0) * perSlice * elem;
    if (type_ == SampleType::Float32 && !swap_) {
        source_->read(offset, values * sizeof(float), reinterpret_cast<unsigned char*>(out));
        return;
    }
    const std::size_t chunk = std::size_t(1) << 16;  // values per step: 512 KiB of doubles at most
    scratch_.resize(chunk * elem);
    for (std::size_t done = 0; done < values;) {
        const std::size_t n = std::min(chunk, values - done);
        source_->read(offset, n * elem, scratch_.data());
        offset += n * elem;
        unsigned char* p = scratch_.data();
        if (swap_)
            for (std::size_t i = 0; i < n; ++i) std::reverse(p + i * elem, p + (i + 1) * elem);
        auto convert = [&](auto sample) {
            using T = decltype(sample);
            for (std::size_t i = 0; i < n; ++i) {
                T x;
                std::memcpy(&x, p + i * sizeof(T), sizeof(T));
                out[done + i] = narrowToFloat(double(x));
            }
        };
        switch (type_) {
            case SampleType::Float32: std::memcpy(out + done, p, n * sizeof(float)); break;
            case SampleType::Float64: convert(double()); break;
            case SampleType::Int8: convert(std::int8_t()); break;
            case SampleType::UInt8: convert(std::uint8_t()); break;
            case SampleType::Int16: convert(std::int16_t()); break;
            case SampleType::UInt16: convert(std::uint16_t()); break;
            case SampleType::Int32: convert(std::int32_t()); break;
            case SampleType::UInt32: convert(std::uint32_t()); break;
        }
        done += n;
    }
}

}  // namespace pv
