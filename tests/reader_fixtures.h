// Shared helpers of the reader tests: fixtures, sample values, option builders, the slice-wise read check.
#pragma once
#include <zlib.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "converter/volume_reader.h"
#include "test_bytes.h"

namespace readertest {

// Committed fixtures written by tests/make_vti_fixtures.py, found next to this source file.
const std::filesystem::path kFixtures = std::filesystem::path(__FILE__).parent_path() / "data" / "vti";

using pvtest::TempDir;
using pvtest::bytesOf;
using pvtest::readBytes;
using pvtest::writeBytes;

inline std::string gzipOf(const std::string& data) {
    z_stream z{};
    REQUIRE(deflateInit2(&z, 6, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY) == Z_OK);
    std::string out(deflateBound(&z, uLong(data.size())) + 64, '\0');
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
    z.avail_in = uInt(data.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = uInt(out.size());
    REQUIRE(deflate(&z, Z_FINISH) == Z_STREAM_END);
    out.resize(z.total_out);
    deflateEnd(&z);
    return out;
}

// Sample values that survive float narrowing exactly, distinct per index.
inline std::vector<double> sampleValues(std::size_t n) {
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = double(i) * 0.25 - 7.5;
    return v;
}

inline pv::ReaderOptions rawOpts(pv::Dims dims, int comps = 3) {
    pv::ReaderOptions o;
    o.dims = dims;
    o.haveDims = true;
    o.components = comps;
    return o;
}

inline pv::ReaderOptions arrayOpts(const std::string& array) {
    pv::ReaderOptions o;
    o.array = array;
    return o;
}

// Reading slice by slice (in uneven batches, and once more backwards) must give what one whole read gives.
inline void requireSlicesMatchWhole(const std::string& path, const pv::ReaderOptions& opts) {
    const pv::Grid whole = pv::readVolume(*pv::openVolume(path, opts));
    auto r = pv::openVolume(path, opts);
    const int nz = r->lattice().dims[2];
    const std::size_t perSlice = std::size_t(r->lattice().dims[0]) * r->lattice().dims[1] * r->components();
    std::vector<float> got(whole.data.size(), -999.f);
    for (int k0 = 0; k0 < nz;) {
        const int k1 = std::min(nz, k0 + 1 + k0 % 2);
        r->readSlices(k0, k1, got.data() + std::size_t(k0) * perSlice);
        k0 = k1;
    }
    REQUIRE(got == whole.data);
    std::vector<float> slice(perSlice);
    for (int k = nz - 1; k >= 0; --k) {
        r->readSlices(k, k + 1, slice.data());
        REQUIRE(std::equal(slice.begin(), slice.end(), whole.data.begin() + std::ptrdiff_t(std::size_t(k) * perSlice)));
    }
    r->readSlices(0, 0, slice.data());  // an empty range is fine
    REQUIRE_THROWS_AS(r->readSlices(0, nz + 1, got.data()), pv::Error);
    REQUIRE_THROWS_AS(r->readSlices(-1, 1, got.data()), pv::Error);
}

// The fixtures' analytic fields (see tests/make_vti_fixtures.py): values compared exactly after float rounding.
inline void requireFixtureField(const pv::Grid& g, bool other) {
    REQUIRE(g.dims() == pv::Dims{5, 4, 3});
    REQUIRE(g.components == 3);
    REQUIRE(g.lattice.origin == pv::Vec3d{1, 2, 3});
    REQUIRE(g.lattice.spacing == pv::Vec3d{0.5, 0.25, 2});
    int wrong = 0;
    for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 5; ++i) {
                const double x = 1 + 0.5 * i, y = 2 + 0.25 * j, z = 3 + 2.0 * k;
                const double e[3] = {other ? x * y : x + 2 * y, other ? z - y : y * z, other ? x * x + z : 0.5 - x};
                for (int a = 0; a < 3; ++a) wrong += g.at(i, j, k)[a] != float(e[a]);
            }
    REQUIRE(wrong == 0);
}

inline const char* const kVtkFixtures[] = {
    "ascii.vti",           "binary.vti",         "binary_u32.vti",           "binary_zlib.vti",
    "binary_zlib_u32.vti", "appended_raw.vti",   "appended_raw_u32_be.vti",  "appended_raw_zlib.vti",
    "appended_raw_zlib_blocks.vti", "appended_base64.vti", "appended_base64_zlib.vti", "legacy_ascii.vtk",
    "legacy_binary.vtk"};

inline std::string fixture(const std::string& name) { return (kFixtures / name).string(); }

// Rewrites a fixture with one substring replaced (which must be there).
inline std::string patchedFixture(const TempDir& dir, const std::string& name, const std::string& from,
                           const std::string& to) {
    std::string s = readBytes(fixture(name));
    const std::size_t at = s.find(from);
    REQUIRE(at != std::string::npos);
    s.replace(at, from.size(), to);
    const std::string out = dir.file("patched-" + name);
    writeBytes(out, s);
    return out;
}

// Offset of the first appended byte (just past '_').
inline std::size_t appendedStart(const std::string& s) {
    const std::size_t tag = s.find("<AppendedData");
    REQUIRE(tag != std::string::npos);
    return s.find('_', tag) + 1;
}

}  // namespace readertest
