// Tests of ParaView camera files: a file ParaView 5.11 wrote reads, ours read back bit for bit, bad ones get one
// clear line, and `render --camera` renders exactly the camera the file holds.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "process_run.h"
#include "render/camera_file.h"

using Catch::Contains;
using pvtest::Scratch;

namespace {

std::string write(const Scratch& s, const std::string& name, const std::string& text) {
    std::ofstream(s / name) << text;
    return s / name;
}

// A camera file from pvccText with one line replaced.
std::string patched(const Scratch& s, const std::string& from, const std::string& to) {
    pv::CameraSpec c;
    c.position = pv::Vec3d{1, 2, 3};
    c.target = pv::Vec3d{0, 0, 0};
    std::string text = pv::pvccText(c);
    const std::size_t at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    return write(s, "patched.pvcc", text);
}

}  // namespace

TEST_CASE("a camera file ParaView 5.11 wrote reads as its camera", "[camera]") {
    // tests/data/paraview_written.pvcc: pvpython's vtkSMCameraConfigurationWriter on a render view with
    // CameraPosition 1.5 -9 4.2, CameraFocalPoint 0.1 0.2 0.3, CameraViewUp 0 0 1, CameraViewAngle 32.
    const pv::CameraSpec c = pv::readPvcc("../tests/data/paraview_written.pvcc");
    CHECK(*c.position == pv::Vec3d{1.5, -9, 4.2});
    CHECK(*c.target == pv::Vec3d{0.1, 0.2, 0.3});
    CHECK(c.up == pv::Vec3d{0, 0, 1});
    CHECK(c.fovDeg == 32);
}

TEST_CASE("a camera file we write reads back to the same doubles", "[camera]") {
    Scratch s;
    pv::CameraSpec c;
    c.position = pv::Vec3d{0.1 + 0.2, -1e-300, 12345.678901234567};
    c.target = pv::Vec3d{-0.0, 1.0 / 3.0, 2.5e17};
    c.up = pv::Vec3d{0.6, 0.8, 1e-17};
    c.fovDeg = 27.123456789012345;
    pv::writePvcc(s / "c.pvcc", c);
    const pv::CameraSpec r = pv::readPvcc(s / "c.pvcc");
    CHECK(*r.position == *c.position);
    CHECK(*r.target == *c.target);
    CHECK(r.up == c.up);
    CHECK(r.fovDeg == c.fovDeg);
    // ParaView's layout: one RenderView proxy under the PVCameraConfiguration root, the centre of rotation at the
    // focal point, perspective projection.
    const std::string text = pvtest::slurp(s / "c.pvcc");
    CHECK_THAT(text, Contains("<PVCameraConfiguration description=\"ParaView camera configuration\" version=\"1.0\">"));
    CHECK_THAT(text, Contains("<Proxy group=\"views\" type=\"RenderView\""));
    CHECK_THAT(text, Contains("<Property name=\"CenterOfRotation\""));
    CHECK_THAT(text, Contains("<Property name=\"CameraParallelProjection\" id=\"1.CameraParallelProjection\" "
                              "number_of_elements=\"1\">\n      <Element index=\"0\" value=\"0\"/>"));
    CHECK_THAT(text, Contains("<Element index=\"0\" value=\"0.30000000000000004\"/>"));
    CHECK(s.fileCount() == 1);  // the temporary file was renamed, not left behind
}

TEST_CASE("bad camera files get one line naming the file and the fault", "[camera]") {
    Scratch s;
    CHECK_THROWS_WITH(pv::readPvcc(s / "missing.pvcc"), Contains("cannot read camera file") && Contains("missing.pvcc"));
    CHECK_THROWS_WITH(pv::readPvcc(write(s, "text.pvcc", "CameraPosition 1 2 3\n")), Contains("is not XML"));
    CHECK_THROWS_WITH(pv::readPvcc(write(s, "cut.pvcc", "<PVCameraConfiguration><Proxy group=\"views\">")),
                      Contains("is not XML") && Contains("line 1"));
    CHECK_THROWS_WITH(pv::readPvcc(write(s, "state.pvsm", "<ServerManagerState version=\"5.11.0\"/>")),
                      Contains("not a ParaView camera configuration (root element <ServerManagerState>)"));
    CHECK_THROWS_WITH(pv::readPvcc(patched(s, "name=\"CameraViewUp\"", "name=\"CameraViewUpX\"")),
                      Contains("has no CameraViewUp property"));
    CHECK_THROWS_WITH(pv::readPvcc(patched(s, "<Element index=\"2\" value=\"3\"/>", "")),
                      Contains("property CameraPosition lacks an element"));
    CHECK_THROWS_WITH(pv::readPvcc(patched(s, "value=\"3\"", "value=\"3m\"")),
                      Contains("property CameraPosition has a value that is not a finite number: '3m'"));
    CHECK_THROWS_WITH(pv::readPvcc(patched(s, "value=\"3\"", "value=\"nan\"")), Contains("not a finite number"));
    CHECK_THROWS_WITH(pv::readPvcc(patched(s, "<Element index=\"2\" value=\"3\"/>", "<Element index=\"7\" value=\"3\"/>")),
                      Contains("property CameraPosition has an element with a bad index"));
    CHECK_THROWS_WITH(pv::readPvcc(patched(s, "<Element index=\"0\" value=\"0\"/>\n    </Property>\n  </Proxy>",
                                           "<Element index=\"0\" value=\"1\"/>\n    </Property>\n  </Proxy>")),
                      Contains("uses a parallel projection, which pvcast does not render"));
    CHECK_THROWS_WITH(pv::readPvcc(patched(s, "value=\"30\"", "value=\"180\"")), Contains("CameraViewAngle outside (0, 180)"));
    // Writing into a folder that does not exist fails before anything is left behind.
    pv::CameraSpec c;
    c.position = pv::Vec3d{1, 2, 3};
    c.target = pv::Vec3d{0, 0, 0};
    CHECK_THROWS_WITH(pv::writePvcc(s / "no/such/dir/c.pvcc", c), Contains("cannot write"));
}

TEST_CASE("render --camera renders the file's camera exactly as the same camera on the command line", "[camera][cli]") {
    Scratch s;
    const std::string cam = "--camera-position 1.25 -7.5 3.0625 --camera-target -2.5 0.125 0.5 --camera-up 0.25 0 1 --fov 35";
    pv::CameraSpec c;
    c.position = pv::Vec3d{1.25, -7.5, 3.0625};
    c.target = pv::Vec3d{-2.5, 0.125, 0.5};
    c.up = pv::Vec3d{0.25, 0, 1};
    c.fovDeg = 35;
    pv::writePvcc(s / "view.pvcc", c);
    const std::string common = "render stuart --dims 40 40 40 --width 96 --height 64 --backend cpu -q ";
    REQUIRE(pvtest::pvcast(s, common + cam + " -o " + (s / "flags.png")).status == 0);
    REQUIRE(pvtest::pvcast(s, common + "--camera " + (s / "view.pvcc") + " -o " + (s / "file.png")).status == 0);
    CHECK(pvtest::slurp(s / "flags.png") == pvtest::slurp(s / "file.png"));

    const pvtest::Run both = pvtest::pvcast(s, common + "--camera " + (s / "view.pvcc") + " --fov 20 -o " + (s / "x.png"));
    CHECK(both.status != 0);
    CHECK_THAT(both.err, Contains("--camera excludes --fov"));
    const pvtest::Run bad = pvtest::pvcast(s, common + "--camera " + (s / "nope.pvcc") + " -o " + (s / "x.png"));
    CHECK(bad.status == 1);
    CHECK(bad.err == "pvcast: error: cannot read camera file '" + (s / "nope.pvcc") + "': No such file or directory\n");
    CHECK_FALSE(std::filesystem::exists(s / "x.png"));
}
