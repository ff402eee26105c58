// The one VolumeReader behind most formats: a stored array of float32/float64 samples in either byte order.
#pragma once
#include <memory>
#include <string>

#include "converter/byte_source.h"
#include "converter/volume_reader.h"

namespace pv {

// Velocity arrays are floats; the integer types serve masks (--mask-array, VTK's vtkGhostType and
// vtkValidPointMask), whose values every float holds exactly.
enum class SampleType { Float32, Float64, Int8, UInt8, Int16, UInt16, Int32, UInt32 };
inline std::size_t sampleBytes(SampleType t) {
    switch (t) {
        case SampleType::Int8:
        case SampleType::UInt8: return 1;
        case SampleType::Int16:
        case SampleType::UInt16: return 2;
        case SampleType::Float64: return 8;
        default: return 4;
    }
}
bool hostIsBigEndian();
// A double as float, beyond float range as +-Inf explicitly (a plain cast would be undefined behaviour); readers
// downstream refuse non-finite values with a clear message.
float narrowToFloat(double d);

// Samples are node-interleaved, x fastest, exactly as VolumeReader hands them out, so z-slice k is one
// contiguous byte range of the source. Doubles are narrowed to float through a bounded buffer.
class ArrayReader : public VolumeReader {
public:
    // Throws pv::Error when the source holds fewer bytes than the lattice needs.
    ArrayReader(const std::string& path, const Lattice& lattice, int components, SampleType type, bool bigEndian,
                std::unique_ptr<ByteSource> source, std::string description);
    void readSlices(int k0, int k1, float* out) override;
    // The snapshot's time, when its file records one (a NRRD "time:=" key).
    void setTime(double t) { time_ = t; }

private:
    SampleType type_;
    bool swap_;
    std::unique_ptr<ByteSource> source_;
    std::vector<unsigned char> scratch_;
};

}  // namespace pv
