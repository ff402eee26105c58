// 2D time series: frames stacked into (u, v, 1), frame-by-frame errors, and frame-list expansion.
#include <catch2/catch.hpp>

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

// ---- 2D time series ------------------------------------------------------------------------------

TEST_CASE("2D time series of raw frames stacks (u, v, 1)", "[readers]") {
    TempDir dir;
    const int nx = 4, ny = 3;
    for (int comps : {2, 3}) {
        std::vector<std::string> frames;
        for (int t = 0; t < 3; ++t) {
            std::vector<float> f(std::size_t(nx) * ny * comps);
            for (std::size_t n = 0; n < f.size(); ++n) f[n] = float(t * 100 + int(n));
            frames.push_back(dir.file("frame" + std::to_string(t) + "_" + std::to_string(comps) + ".raw"));
            writeBytes(frames.back(), bytesOf(f, false));
        }
        pv::ReaderOptions o = rawOpts({nx, ny, 1}, comps);
        o.origin = {1, 2, 5};
        o.spacing = {0.5, 0.25, 1};
        o.dt = 0.125;
        auto r = pv::openTimeSeries(frames, o);
        REQUIRE_THAT(r->description(), Contains("3 frames"));
        REQUIRE(r->components() == 3);
        REQUIRE(r->lattice().dims == pv::Dims{nx, ny, 3});
        REQUIRE(r->lattice().spacing == pv::Vec3d{0.5, 0.25, 0.125});
        REQUIRE(r->lattice().origin == pv::Vec3d{1, 2, 5});
        const pv::Grid g = pv::readVolume(*r);
        for (int t = 0; t < 3; ++t)
            for (int j = 0; j < ny; ++j)
                for (int i = 0; i < nx; ++i) {
                    const int n = (j * nx + i) * comps;
                    REQUIRE(g.at(i, j, t)[0] == float(t * 100 + n));
                    REQUIRE(g.at(i, j, t)[1] == float(t * 100 + n + 1));
                    REQUIRE(g.at(i, j, t)[2] == 1.f);
                }
        std::vector<float> slice(std::size_t(nx) * ny * 3);
        r->readSlices(2, 3, slice.data());
        REQUIRE(std::equal(slice.begin(), slice.end(), g.at(0, 0, 2)));
    }
}

TEST_CASE("2D time series of VTK XML frames with a 2-component array", "[readers]") {
    TempDir dir;
    std::vector<std::string> frames;
    for (int t = 0; t < 3; ++t) {
        std::string values;
        for (int n = 0; n < 4 * 3; ++n) values += std::to_string(t) + " " + std::to_string(n) + " ";
        frames.push_back(dir.file("uv" + std::to_string(t) + ".vti"));
        writeBytes(frames.back(),
                   "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\">\n"
                   "<ImageData WholeExtent=\"0 3 0 2 0 0\" Origin=\"-1 -2 0\" Spacing=\"0.5 0.5 1\">\n"
                   "<Piece Extent=\"0 3 0 2 0 0\"><PointData>\n"
                   "<DataArray type=\"Float32\" Name=\"p\" format=\"ascii\">1 1 1 1 1 1 1 1 1 1 1 1</DataArray>\n"
                   "<DataArray type=\"Float64\" Name=\"uv\" NumberOfComponents=\"2\" format=\"ascii\">\n" + values +
                   "\n</DataArray></PointData></Piece></ImageData></VTKFile>\n");
    }
    pv::ReaderOptions o;
    o.dt = 0.5;
    const pv::Grid g = pv::readVolume(*pv::openTimeSeries(frames, o));
    REQUIRE(g.dims() == pv::Dims{4, 3, 3});
    REQUIRE(g.lattice.origin == pv::Vec3d{-1, -2, 0});
    REQUIRE(g.lattice.spacing == pv::Vec3d{0.5, 0.5, 0.5});
    for (int t = 0; t < 3; ++t)
        for (int n = 0; n < 12; ++n) {
            const float* p = g.at(n % 4, n / 4, t);
            REQUIRE((p[0] == float(t) && p[1] == float(n) && p[2] == 1.f));
        }
    // A 2-component array is only a default for frames; a 3D volume still wants 3 components.
    REQUIRE_THROWS_WITH(pv::openVolume(frames[0], pv::ReaderOptions{}), Contains("dims must be at least 2"));
}

TEST_CASE("2D time series errors name the frame", "[readers]") {
    TempDir dir;
    const std::vector<float> frame(4 * 3 * 2, 1.f);
    for (const char* n : {"a.raw", "b.raw", "c.raw"}) writeBytes(dir.file(n), bytesOf(frame, false));
    writeBytes(dir.file("short.raw"), bytesOf(std::vector<float>(5, 1.f), false));
    pv::ReaderOptions o = rawOpts({4, 3, 1}, 2);
    REQUIRE_THROWS_WITH(pv::openTimeSeries({dir.file("a.raw"), dir.file("short.raw"), dir.file("c.raw")}, o),
                        Contains("short.raw") && Contains("truncated"));
    REQUIRE_THROWS_WITH(pv::openTimeSeries({dir.file("a.raw")}, o), Contains("at least 2 frames"));
    o.dt = 0;
    REQUIRE_THROWS_WITH(pv::openTimeSeries({dir.file("a.raw"), dir.file("b.raw")}, o), Contains("dt is 0"));
    o = rawOpts({2, 3, 2}, 2);
    REQUIRE_THROWS_WITH(pv::openTimeSeries({dir.file("a.raw"), dir.file("b.raw")}, o), Contains("needs dims NX NY 1"));
    o = rawOpts({12, 2, 1}, 1);
    REQUIRE_THROWS_WITH(pv::openTimeSeries({dir.file("a.raw"), dir.file("b.raw")}, o), Contains("needs 2 (u, v)"));

    // NRRD frames carry their own geometry, so a frame can disagree with the first one.
    auto nrrdFrame = [&](const std::string& name, const std::string& spacing) {
        writeBytes(dir.file(name), "NRRD0004\ntype: float\ndimension: 4\nsizes: 2 4 3 1\nendian: little\n"
                                   "encoding: raw\nspacings: nan " + spacing + " 1\n\n" + bytesOf(frame, false));
        return dir.file(name);
    };
    const std::vector<std::string> good{nrrdFrame("f1.nrrd", "1 1"), nrrdFrame("f2.nrrd", "1 1")};
    REQUIRE(pv::openTimeSeries(good, pv::ReaderOptions{})->lattice().dims == pv::Dims{4, 3, 2});
    REQUIRE_THROWS_WITH(pv::openTimeSeries({good[0], good[1], nrrdFrame("f3.nrrd", "1 2")}, pv::ReaderOptions{}),
                        Contains("frame '" + dir.file("f3.nrrd") + "' has dims 4 3 1") && Contains("spacing (1, 2, 1)") &&
                            Contains("but frame '" + dir.file("f1.nrrd") + "'"));
}

TEST_CASE("expandFrameList: glob, comma list and @file, in natural order", "[readers]") {
    TempDir dir;
    for (const char* n : {"frame10.raw", "frame2.raw", "frame1.raw", "other.txt"}) writeBytes(dir.file(n), "x");
    const std::vector<std::string> want{dir.file("frame1.raw"), dir.file("frame2.raw"), dir.file("frame10.raw")};
    REQUIRE(pv::expandFrameList(dir.file("frame*.raw")) == want);
    REQUIRE(pv::expandFrameList(want[2] + "," + want[0] + ", " + want[1]) == want);
    writeBytes(dir.file("list.txt"), "# frames\nframe10.raw\n\n  frame2.raw\n" + want[0] + "\n");
    REQUIRE(pv::expandFrameList("@" + dir.file("list.txt")) == want);
    REQUIRE_THROWS_WITH(pv::expandFrameList(dir.file("nothing*.raw")), Contains("no files match"));
    REQUIRE_THROWS_WITH(pv::expandFrameList("@" + dir.file("missing.txt")), Contains("cannot open frame list"));
    REQUIRE_THROWS_WITH(pv::expandFrameList("a,,b"), Contains("empty entry"));
    REQUIRE(pv::expandFrameList("x007,x7,x06,x10") == std::vector<std::string>{"x06", "x007", "x7", "x10"});
}

