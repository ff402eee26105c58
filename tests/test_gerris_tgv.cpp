// The TGV data set shrunk: datasets/tgv/make_dataset.sh at 16^3 for three snapshots, a real gerris3D run streamed
// into a series container with w = Da, sampled on a lattice symmetric about the box's mid-planes.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include "container/pvb_series.h"
#include "converter/volume_reader.h"
#include "gerris_util.h"

namespace fs = std::filesystem;

namespace {

const double kPi = 3.14159265358979323846;

}  // namespace

TEST_CASE("a tiny TGV run streams its snapshots into a Da series on a lattice symmetric about the mid-planes", "[gerris]") {
    pvtest::requireGerris3D();
    pvtest::TempDir dir;
    const std::string out = dir.file("tgv.pvb"), work = dir.file("work");
    pvtest::runIn(dir, std::string("PVCAST=") + PV_CLI_PATH + " " + PV_SOURCE_DIR +
                           "/datasets/tgv/make_dataset.sh --level 4 --samples 16 --end 0.5 --every 0.25 --jobs 1 "
                           "--work " + work + " -o " + out);
    const std::string log = pvtest::readBytes(dir.file("run.log"));
    INFO(log);
    // The dissipation check ran and found the initial energy 1/8.
    CHECK(log.find("tgv:   0.00  0.12500") != std::string::npos);
    // The text snapshots are gone, their NRRDs (with their times) stay.
    std::size_t texts = 0, nrrds = 0;
    for (const auto& e : fs::directory_iterator(work))
        texts += e.path().extension() == ".txt" && e.path().filename().string().rfind("snap-", 0) == 0;
    for (const auto& e : fs::directory_iterator(work + "/snapshots")) nrrds += e.path().extension() == ".nrrd";
    CHECK(texts == 0);
    CHECK(nrrds == 3);

    pv::PvbSeries series(out);
    REQUIRE(series.size() == 3);
    CHECK(series.index().w == "Da");
    for (int k = 0; k < 3; ++k) CHECK(series.axis().times()[std::size_t(k)] == Approx(0.25 * k).margin(1e-6));
    CHECK(series.openStep(1)->info().wKind == 3);
    const pv::Lattice& L = series.lattice();
    const double h = 2 * kPi / 16;
    CHECK(L.dims == pv::Dims{16, 16, 16});
    for (int a = 0; a < 3; ++a) {
        CHECK(L.spacing[std::size_t(a)] == Approx(h));
        CHECK(L.origin[std::size_t(a)] == Approx(-kPi + h / 2));
        CHECK(L.upper()[std::size_t(a)] == Approx(-L.origin[std::size_t(a)]));  // nodes symmetric about 0
    }

    // The first snapshot is the initial field sampled at the cell centres: it has the flow's mirror symmetries
    // v(Rx) = R v(x) exactly (about x = 0 here). Gerris' scheme does not keep them exactly: the last snapshot is off
    // by a few tenths of a percent of |v| (see the README); a lattice off by a cell would be off by tens of percent.
    auto asymmetry = [&](const std::string& snapshot, double& time) {
        auto reader = pv::openVolume(work + "/snapshots/" + snapshot, pv::ReaderOptions{});
        time = reader->time();
        const pv::Grid v = pv::readVolume(*reader);
        double asym = 0, peak = 0;
        for (int k = 0; k < 16; ++k)
            for (int j = 0; j < 16; ++j)
                for (int i = 0; i < 16; ++i)
                    for (int c = 0; c < 3; ++c) {
                        const double x = v.at(i, j, k)[c], m = v.at(15 - i, j, k)[c] * (c == 0 ? -1 : 1);
                        asym = std::max(asym, std::abs(m - x));
                        peak = std::max(peak, std::abs(x));
                    }
        return asym / peak;
    };
    double t0 = -1, t2 = -1;
    CHECK(asymmetry("snap-0000.0000.nrrd", t0) < 1e-6);
    CHECK(t0 == Approx(0).margin(1e-9));
    const double late = asymmetry("snap-0000.5000.nrrd", t2);
    INFO("asymmetry at t = " << t2 << ": " << late);
    CHECK(t2 == Approx(0.5).margin(1e-6));
    CHECK(late < 0.02);
}
