// What each subcommand's -o may name: the policy's answers, the CLI's refusals, and the .vtp and .vti writers'
// files read back (by pvcast here; by ParaView's VTK in tests/test_vtk_xml.py).
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "cli_run.h"
#include "converter/field_io.h"
#include "core/error.h"
#include "core/generators.h"
#include "core/output_formats.h"

namespace fs = std::filesystem;

using Catch::Contains;
using pv::OutputFormat;
using pvtest::Scratch;

TEST_CASE("each subcommand's -o takes the extensions it writes, in any case, and refuses the rest", "[cli]") {
    CHECK(pv::outputFormat("extract", "a/lines.vtk") == OutputFormat::VtkLegacy);
    CHECK(pv::outputFormat("extract", "lines.VTP") == OutputFormat::VtkPolyData);
    CHECK(pv::outputFormat("render", "x.Png") == OutputFormat::Png);
    CHECK(pv::outputFormat("view", "x.png") == OutputFormat::Png);
    CHECK(pv::outputFormat("convert", "flow.pvb") == OutputFormat::Pvb);
    CHECK(pv::outputFormat("convert", "snap.nrrd") == OutputFormat::NrrdAttached);
    CHECK(pv::outputFormat("generate", "f.nhdr") == OutputFormat::NrrdDetached);
    CHECK(pv::outputFormat("generate", "f.nrrd") == OutputFormat::NrrdAttached);
    CHECK(pv::outputFormat("generate", "f.raw") == OutputFormat::Raw);
    CHECK(pv::outputFormat("generate", "f.vti") == OutputFormat::VtkImageData);
    CHECK_THROWS_WITH(pv::outputFormat("render", "x.jpg"), "-o 'x.jpg': render writes a .png file, not .jpg");
    CHECK_THROWS_WITH(pv::outputFormat("extract", "x.vtu"), "-o 'x.vtu': extract writes a .vtk or .vtp file, not .vtu");
    CHECK_THROWS_WITH(pv::outputFormat("generate", "x"),
                      "-o 'x': generate writes a .nhdr, .nrrd, .raw or .vti file, and this name has no extension");
    CHECK_THROWS_WITH(pv::outputFormat("view", "s.bmp", "--screenshot"), Contains("--screenshot 's.bmp'"));
    CHECK_THROWS_AS(pv::outputFormat("info", "x.txt"), pv::Error);  // info writes no -o
    // A FIFO says nothing by its name: it gets the command's first format.
    Scratch s;
    REQUIRE(::mkfifo((s / "pipe").c_str(), 0600) == 0);
    CHECK(pv::outputFormat("extract", s / "pipe") == OutputFormat::VtkLegacy);
    CHECK(pv::outputFormat("generate", s / "pipe") == OutputFormat::NrrdDetached);
}

TEST_CASE("an -o of a kind the subcommand does not write is refused with one line before any work", "[cli]") {
    Scratch s;
    struct Refusal {
        std::string args, output;
    };
    for (const Refusal& r : {Refusal{"render stuart --dims 16 16 16 -o ", "x.jpg"},
                             Refusal{"extract stuart --dims 16 16 16 -o ", "x.obj"},
                             Refusal{"convert stuart --dims 16 16 16 -o ", "x.vtk"},
                             Refusal{"generate stuart --dims 16 16 16 -o ", "x.f32"},
                             Refusal{"view stuart --dims 16 16 16 --screenshot ", "x.tif"}}) {
        INFO(r.args + r.output);
        pvtest::requireCleanFailure(pvtest::pvcast(s, r.args + (s / r.output)), "'" + (s / r.output) + "': ");
        CHECK(s.fileCount() == 0);
    }
}

TEST_CASE("generate -o x.vti writes VTK XML ImageData that pvcast reads back exactly", "[cli]") {
    Scratch s;
    const pvtest::Run g = pvtest::pvcast(s, "generate tornado --dims 20 17 9 -o " + (s / "t.vti"));
    INFO(g.err);
    REQUIRE(g.status == 0);
    const pv::Grid want = pv::generate("tornado", {20, 17, 9}), got = pv::readField(s / "t.vti", pv::RawOptions{});
    CHECK(got.lattice.dims == want.lattice.dims);
    CHECK(got.lattice.origin == want.lattice.origin);
    CHECK(got.lattice.spacing == want.lattice.spacing);  // %.17g: the doubles round-trip
    CHECK(got.data == want.data);
    // And it converts and renders as the field itself does.
    REQUIRE(pvtest::pvcast(s, "render " + (s / "t.vti") + " --width 24 --height 24 -q -o " + (s / "a.png")).status == 0);
    REQUIRE(pvtest::pvcast(s, "render tornado --dims 20 17 9 --width 24 --height 24 -q -o " + (s / "b.png")).status == 0);
    CHECK(pvtest::slurp(s / "a.png") == pvtest::slurp(s / "b.png"));
}
