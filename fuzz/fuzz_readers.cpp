// libFuzzer targets for the converter's readers: one binary per format (PV_FUZZ_READER picks it at compile time).
// Any pv::Error is a clean refusal; everything else (a crash, a sanitizer report, another exception) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "converter/reader_formats.h"
#include "core/error.h"
#include "fuzz_input.h"

namespace {

// Reads what a successfully opened reader serves, as the converter would: slice by slice, bounded so that a valid
// but large lattice (which the converter streams) does not exhaust the fuzzer's memory.
void readAll(pv::VolumeReader& r) {
    const pv::Dims& d = r.lattice().dims;
    const double slice = double(d[0]) * double(d[1]) * double(r.components());
    if (slice > double(1 << 22)) return;
    std::vector<float> buf(static_cast<std::size_t>(slice));
    for (int k = 0; k < d[2] && k < 64; ++k) r.readSlices(k, k + 1, buf.data());
    if (d[2] > 1) r.readSlices(d[2] - 1, d[2], buf.data());  // a backward read restarts sequential decoders
}

// Raw input has no header: the fuzzer's first four bytes choose dims (2..9 each), sample type, byte order and
// component count, so it explores the size checks as well as the samples.
std::unique_ptr<pv::VolumeReader> openRaw(const std::uint8_t*& data, std::size_t& size, const std::string& path) {
    pv::ReaderOptions o;
    if (size >= 4) {
        o.dims = {2 + data[0] % 8, 2 + data[1] % 8, 2 + data[2] % 8};
        o.rawType = (data[3] & 1) ? pv::ReaderOptions::Type::Float64 : pv::ReaderOptions::Type::Float32;
        o.bigEndian = (data[3] & 2) != 0;
        o.components = 1 + (data[3] >> 2) % 4;
        o.haveDims = true;
    }
    return pv::openRawVolume(path, o, (size >= 4 && (data[3] & 64)) ? pv::Shape::Frame : pv::Shape::Volume);
}

std::unique_ptr<pv::VolumeReader> open(const std::uint8_t* data, std::size_t size, const std::string& path) {
    pv::ReaderOptions o;
#if PV_FUZZ_READER == 1
    return openRaw(data, size, path);
#elif PV_FUZZ_READER == 2
    return pv::openNrrdVolume(path, pv::Shape::Volume);
#elif PV_FUZZ_READER == 3
    o.array = size % 3 == 0 ? "velocity" : "";
    return pv::openVtkLegacyVolume(path, o, pv::Shape::Volume);
#elif PV_FUZZ_READER == 4
    o.array = size % 3 == 0 ? "velocity" : "";
    return pv::openVtiVolume(path, o, size % 5 == 0 ? pv::Shape::Frame : pv::Shape::Volume);
#elif PV_FUZZ_READER == 5
    return pv::openVdbVolume(path, o, pv::Shape::Volume);
#elif PV_FUZZ_READER == 6
    return pv::openGerrisVolume(path, o, pv::Shape::Volume);
#else
#error "PV_FUZZ_READER must name a reader"
#endif
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    pvfuzz::MemFile file(data, size);
    try {
        auto reader = open(data, size, file.path());
        readAll(*reader);
    } catch (const pv::Error&) {
        // A clean refusal: what bad input must get.
    }
    return 0;
}
