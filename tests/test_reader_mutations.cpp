// Random damage to every reader's inputs: a clean pv::Error naming the file, or a read of a valid field.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <random>

#include <filesystem>
#include <string>
#include <vector>

#include "converter/field_io.h"
#include "converter/volume_reader.h"
#include "core/error.h"
#include "reader_fixtures.h"

namespace fs = std::filesystem;
using Catch::Contains;
using namespace readertest;

namespace {

// What a read of a damaged file may return: a lattice the readers' own checks admit, with one value per component.
void requireValidField(const pv::Grid& g) {
    for (int a = 0; a < 3; ++a) {
        REQUIRE(g.lattice.dims[a] >= 1);
        REQUIRE(std::isfinite(g.lattice.spacing[a]));
        REQUIRE(g.lattice.spacing[a] > 0);
        REQUIRE(std::isfinite(g.lattice.origin[a]));
    }
    REQUIRE(g.components == 3);
    REQUIRE(g.data.size() == g.lattice.nodeCount() * 3);
}

}  // namespace

TEST_CASE("mutated and truncated inputs fail with one clear pv::Error naming the file, or read a valid field",
          "[readers][hostile]") {
    // Random byte damage and cuts, reproducible by seed; PVCAST_FUZZ_TRIALS asks for a longer local run (the libFuzzer
    // targets in fuzz/ go much further, this is the quick version that runs with every test).
    TempDir dir;
    const char* env = std::getenv("PVCAST_FUZZ_TRIALS");
    const int trials = env ? std::atoi(env) : 40;
    std::vector<std::string> originals;
    for (const char* name : kVtkFixtures) originals.push_back(fixture(name));
    const std::vector<double> v = sampleValues(3 * 4 * 3 * 5);
    const std::string nrrd = "NRRD0004\ntype: double\ndimension: 4\nsizes: 3 4 3 5\nspacings: nan 1 2 3\nendian: big\n";
    writeBytes(dir.file("g.nrrd"), nrrd + "encoding: gzip\n\n" + gzipOf(bytesOf(v, true)));
    writeBytes(dir.file("r.nrrd"), nrrd + "encoding: raw\n\n" + bytesOf(v, true));
    originals.push_back(dir.file("g.nrrd"));
    originals.push_back(dir.file("r.nrrd"));
    std::mt19937 rng(20240611);
    int failures = 0, reads = 0, unchanged = 0;
    for (const std::string& original : originals) {
        const std::string bytes = readBytes(original);
        const std::string path = dir.file("m-" + fs::path(original).filename().string());
        for (int trial = 0; trial < trials; ++trial) {
            std::string s = bytes;
            if (trial % 4 == 3) {
                s.resize(rng() % s.size());
            } else {
                for (int n = 1 + int(rng() % 4); n > 0; --n) s[rng() % s.size()] = char(rng());
            }
            writeBytes(path, s);
            for (const char* array : {"velocity", "other"}) {
                INFO(path << " (trial " << trial << ", array " << array << ")");
                try {
                    const pv::Grid g = pv::readVolume(*pv::openVolume(path, arrayOpts(array)));
                    requireValidField(g);
                    ++reads;
                    unchanged += g.data == pv::readVolume(*pv::openVolume(original, arrayOpts(array))).data;
                } catch (const pv::Error& e) {
                    // The one line main() prints: it must say which file, and be one line.
                    const std::string m = e.what();
                    INFO(m);
                    CHECK(m.find(path) != std::string::npos);
                    CHECK(m.find('\n') == std::string::npos);
                    ++failures;
                }
                // Anything else (std::bad_alloc from a lying size, an OpenVDB or std exception, a crash) fails here.
            }
        }
    }
    INFO("reads " << reads << " (" << unchanged << " with the original values), clean failures " << failures);
    CHECK(failures > 0);  // the damage reached the error paths, not only payload bytes
}
