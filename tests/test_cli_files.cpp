// The CLI's files beyond the data (issue 25): camera files, the frame log and the stats file under the input policy
// and the role table: never a FIFO's hang, a device's endless read, an index's allocation, an overwritten input.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "cli_run.h"
#include "render/camera_file.h"

namespace fs = std::filesystem;
using pvtest::Run;
using pvtest::bounded;
using pvtest::Scratch;
using pvtest::requireCleanFailure;
using pvtest::slurp;

namespace {

std::string cameraFile(const Scratch& s, const std::string& name) {
    pv::CameraSpec c;
    c.position = pv::Vec3d{2.5, -6, 3};
    c.target = pv::Vec3d{-1.5, 0, 2};
    pv::writePvcc(s / name, c);
    return s / name;
}

const std::string kRender = "render stuart --dims 24 24 24 --width 48 --height 32 --backend cpu -q ";

}  // namespace

TEST_CASE("a camera file is an input: no output may replace it", "[cli][hostile][policy]") {
    Scratch s;
    const std::string cam = cameraFile(s, "v.pvcc");
    const std::string before = slurp(cam);
    requireCleanFailure(bounded(s, kRender + "--camera " + cam + " -o " + cam),
                        "-o '" + cam + "' is the camera file '" + cam + "'; refusing to overwrite an input");
    requireCleanFailure(bounded(s, kRender + "--camera " + cam + " -o " + (s / "x.png") + " --stats-json " + cam),
                        "--stats-json '" + cam + "' is the camera file");
    fs::create_symlink(cam, s / "link.png");
    requireCleanFailure(bounded(s, kRender + "--camera " + cam + " -o " + (s / "link.png")), "is the camera file");
    CHECK(slurp(cam) == before);
    CHECK_FALSE(fs::exists(s / "x.png"));
    REQUIRE(bounded(s, kRender + "--camera " + cam + " -o " + (s / "ok.png")).status == 0);
}

TEST_CASE("camera files that are FIFOs, devices, directories, huge or index bombs fail at once, naming the file", "[cli][hostile][policy]") {
    Scratch s;
    REQUIRE(::mkfifo((s / "cam.pvcc").c_str(), 0600) == 0);
    requireCleanFailure(bounded(s, kRender + "--camera " + (s / "cam.pvcc") + " -o " + (s / "x.png")),
                        "cannot read camera file '" + (s / "cam.pvcc") + "': it is a FIFO, not a regular file");
    requireCleanFailure(bounded(s, kRender + "--camera /dev/zero -o " + (s / "x.png")),
                        "cannot read camera file '/dev/zero': it is a character device, not a regular file");
    requireCleanFailure(bounded(s, kRender + "--camera " + s.dir.string() + " -o " + (s / "x.png")), "it is a directory");
    { std::ofstream(s / "huge.pvcc"); }
    fs::resize_file(s / "huge.pvcc", std::uintmax_t(1) << 30);  // sparse: takes no disk
    requireCleanFailure(bounded(s, kRender + "--camera " + (s / "huge.pvcc") + " -o " + (s / "x.png")),
                        "camera file '" + (s / "huge.pvcc") + "' is larger than 1 MiB");
    std::string text = slurp(cameraFile(s, "bomb.pvcc"));
    text.replace(text.find("  </Proxy>"), 0, "<Property name=\"Big\"><Element index=\"1000000000\" value=\"1\"/></Property>\n");
    std::ofstream(s / "bomb.pvcc") << text;
    requireCleanFailure(bounded(s, kRender + "--camera " + (s / "bomb.pvcc") + " -o " + (s / "x.png")),
                        "camera file '" + (s / "bomb.pvcc") + "' property Big has an element with a bad index");
    CHECK_FALSE(fs::exists(s / "x.png"));
}

TEST_CASE("view's frame log is an output: never an input, and refused before any window", "[cli][hostile][policy]") {
    Scratch s;
    REQUIRE(bounded(s, "convert moving-center --dims 16 16 16 -q -o " + (s / "in.pvb")).status == 0);
    REQUIRE(bounded(s, "generate moving-center --dims 16 16 16 -q -o " + (s / "g.nhdr")).status == 0);
    const std::string pvb = slurp(s / "in.pvb"), nhdr = slurp(s / "g.nhdr"), raw = slurp(s / "g.raw");
    const std::string cam = cameraFile(s, "v.pvcc");
    std::ofstream(s / "script.txt") << "quit\n";
    fs::create_symlink(s / "g.raw", s / "raw-link");
    // `--frame-log in.pvb` emptied the container and then blamed it ("'in.pvb' is truncated").
    const std::string view = "env -u DISPLAY -u WAYLAND_DISPLAY timeout 30 " + std::string(PV_CLI_PATH) + " view ";
    requireCleanFailure(pvtest::runShell(s, view + (s / "in.pvb") + " --frame-log " + (s / "in.pvb")),
                        "--frame-log '" + (s / "in.pvb") + "' is the input '" + (s / "in.pvb") + "'; refusing to overwrite an input");
    requireCleanFailure(pvtest::runShell(s, view + (s / "g.nhdr") + " --frame-log " + (s / "g.nhdr")), "is the input");
    requireCleanFailure(pvtest::runShell(s, view + (s / "raw-link") + " --dims 16 16 16 --frame-log " + (s / "g.raw")),
                        "is the input");
    requireCleanFailure(pvtest::runShell(s, view + "stuart --camera " + cam + " --frame-log " + cam), "is the camera file");
    requireCleanFailure(pvtest::runShell(s, view + "stuart --script " + (s / "script.txt") + " --frame-log " + (s / "script.txt")),
                        "--frame-log '" + (s / "script.txt") + "' is the script");
    requireCleanFailure(pvtest::runShell(s, view + "stuart --script " + (s / "script.txt") + " --screenshot " + (s / "script.txt")),
                        "--screenshot '" + (s / "script.txt") + "' is the script");
    requireCleanFailure(pvtest::runShell(s, view + "stuart --screenshot " + (s / "a.png") + " --frame-log " + (s / "a.png")),
                        "name the same file");
    CHECK(slurp(s / "in.pvb") == pvb);
    CHECK(slurp(s / "g.nhdr") == nhdr);
    CHECK(slurp(s / "g.raw") == raw);
    CHECK(slurp(s / "script.txt") == "quit\n");
}
