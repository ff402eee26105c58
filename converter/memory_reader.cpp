// The in-memory VolumeReader: strided slices copied (and narrowed) straight into the caller's buffer.
#include "converter/memory_reader.h"

#include <cstring>

#include "converter/reader_formats.h"
#include "core/error.h"

namespace pv {

namespace {

class MemoryReader final : public VolumeReader {
public:
    explicit MemoryReader(const MemoryVolume& m) : m_(m) {
        if (!m.data) throw Error("'" + m.name + "': no data");
        lattice_ = m.lattice;
        components_ = m.components;
        path_ = m.name;
        description_ = std::string("in-memory ") + (m.type == SampleType::Float32 ? "float32" : "float64");
        const std::int64_t e = std::int64_t(sampleBytes(m.type));
        const Dims& d = m.lattice.dims;
        contiguous_ = m.strides[3] == e && m.strides[2] == e * m.components && m.strides[1] == m.strides[2] * d[0] &&
                      m.strides[0] == m.strides[1] * d[1];
    }

    void readSlices(int k0, int k1, float* out) override {
        checkSliceRange(k0, k1);
        const Dims& d = lattice_.dims;
        const auto* base = static_cast<const unsigned char*>(m_.data);
        const std::size_t perSlice = std::size_t(d[0]) * std::size_t(d[1]) * std::size_t(components_);
        if (contiguous_ && m_.type == SampleType::Float32) {
            std::memcpy(out, base + std::int64_t(k0) * m_.strides[0], perSlice * std::size_t(k1 - k0) * sizeof(float));
            return;
        }
        for (int k = k0; k < k1; ++k)
            for (int j = 0; j < d[1]; ++j)
                for (int i = 0; i < d[0]; ++i) {
                    const unsigned char* p = base + k * m_.strides[0] + j * m_.strides[1] + i * m_.strides[2];
                    for (int c = 0; c < components_; ++c, ++out) {
                        if (m_.type == SampleType::Float32) {
                            std::memcpy(out, p + c * m_.strides[3], sizeof(float));
                        } else {
                            double x;
                            std::memcpy(&x, p + c * m_.strides[3], sizeof(double));
                            *out = narrowToFloat(x);
                        }
                    }
                }
    }

private:
    MemoryVolume m_;
    bool contiguous_ = false;
};

}  // namespace

std::unique_ptr<VolumeReader> openMemoryVolume(const MemoryVolume& volume) {
    checkLattice(volume.name, volume.lattice, volume.components, Shape::Volume);
    return std::make_unique<MemoryReader>(volume);
}

}  // namespace pv
