// The library's input policy (issue 25): small input files under a size cap and the regular-file check, the
// file-role table, camera files that cannot size memory by an index, camera motions that cannot leave float range,
// the cancellation hook, and one FrameRenderer shared by threads.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <future>
#include <thread>

#include "core/cancel.h"
#include "core/error.h"
#include "core/file_roles.h"
#include "core/files.h"
#include "core/fields.h"
#include "core/generators.h"
#include "input/scene.h"
#include "render/camera_control.h"
#include "render/camera_file.h"
#include "render/frame_renderer.h"
#include "frame_checks.h"
#include "test_bytes.h"

namespace fs = std::filesystem;
using Catch::Contains;
using pvtest::TempDir;

namespace {

// A camera file as ParaView writes it, with `extra` inside the RenderView proxy.
std::string pvcc(const std::string& extra = "") {
    pv::CameraSpec c;
    c.position = pv::Vec3d{1, 2, 3};
    c.target = pv::Vec3d{0, 0, 0};
    std::string text = pv::pvccText(c);
    const std::size_t at = text.find("  </Proxy>");
    return text.substr(0, at) + extra + text.substr(at);
}

pv::CameraSpec camera() {
    pv::CameraSpec c;
    c.position = pv::Vec3d{3, -4, 2};
    c.target = pv::Vec3d{0.5, 0.5, 0.5};
    return c;
}

}  // namespace

TEST_CASE("small input files are read whole under a cap, and only when regular", "[core][hostile][policy]") {
    TempDir dir;
    pvtest::writeBytes(dir.file("f"), "orbit 10\n");
    CHECK(pv::readInputFile(dir.file("f"), 100, "script") == "orbit 10\n");
    REQUIRE(::mkfifo(dir.file("p").c_str(), 0600) == 0);
    // A FIFO hung `--script` and `--camera` in open(); a directory read as an empty script that never quit.
    CHECK_THROWS_WITH(pv::readInputFile(dir.file("p"), 100, "script"),
                      "cannot read script '" + dir.file("p") + "': it is a FIFO, not a regular file");
    CHECK_THROWS_WITH(pv::readInputFile(dir.path.string(), 100, "script"), Contains("it is a directory, not a regular file"));
    CHECK_THROWS_WITH(pv::readInputFile("/dev/zero", 100, "camera file"),
                      "cannot read camera file '/dev/zero': it is a character device, not a regular file");
    // Past the cap: refused by its size before a byte of it is held.
    pvtest::writeBytes(dir.file("big"), std::string(101, 'x'));
    CHECK_THROWS_WITH(pv::readInputFile(dir.file("big"), 100, "camera file"),
                      "camera file '" + dir.file("big") + "' is larger than 100 bytes, more than a camera file can need; refusing");
    CHECK(pv::readInputFile(dir.file("big"), 101, "camera file").size() == 101);
    pvtest::writeBytes(dir.file("empty"), "");
    CHECK(pv::readInputFile(dir.file("empty"), 100, "script").empty());
}

TEST_CASE("the file-role table keeps every output off the inputs and off the other outputs", "[core][hostile][policy]") {
    TempDir dir;
    pvtest::writeBytes(dir.file("v.pvcc"), pvcc());
    pvtest::writeBytes(dir.file("in.pvb"), "container");
    fs::create_symlink(dir.file("in.pvb"), dir.file("link.pvb"));
    pv::FileRoles roles;
    roles.input("the input", dir.file("in.pvb"));
    roles.input("the camera file", dir.file("v.pvcc"));
    roles.input("the script", dir.file("missing.txt"));  // not there: nothing to protect, the reader says so
    CHECK_THROWS_WITH(roles.output("-o", dir.file("v.pvcc")),
                      "-o '" + dir.file("v.pvcc") + "' is the camera file '" + dir.file("v.pvcc") + "'; refusing to overwrite an input");
    CHECK_THROWS_WITH(roles.output("--frame-log", dir.file("link.pvb")), Contains("is the input '" + dir.file("in.pvb") + "'"));
    roles.output("-o", dir.file("out.png"));
    roles.output("-o", dir.file("out.png"));  // the same role naming the same file again: one entry
    CHECK_THROWS_WITH(roles.output("--stats-json", dir.file("out.png")),
                      "-o '" + dir.file("out.png") + "' and --stats-json '" + dir.file("out.png") +
                          "' name the same file; each output needs its own");
    // Later writes (a script's screenshots) are checked, not remembered: two steps may write one file in turn.
    CHECK_THROWS_WITH(roles.checkWrite("`save-camera`", dir.file("v.pvcc")), Contains("is the camera file"));
    CHECK_THROWS_WITH(roles.checkWrite("`screenshot`", dir.file("./out.png")), Contains("name the same file"));
    roles.checkWrite("`screenshot`", dir.file("shot.png"));
    roles.checkWrite("`screenshot`", dir.file("shot.png"));
    CHECK(pvtest::readBytes(dir.file("in.pvb")) == "container");
}

TEST_CASE("camera files cannot size memory by an element index, nor expand entities, nor be devices", "[camera][hostile][policy]") {
    TempDir dir;
    // 848 bytes asked for 2.4 GB: an index without number_of_elements resized the property's vector to it.
    const std::string bomb = pvcc("    <Property name=\"CameraFocalDisk\"><Element index=\"300000000\" value=\"1\"/></Property>\n");
    pvtest::writeBytes(dir.file("bomb.pvcc"), bomb);
    CHECK(bomb.size() < 2000);
    CHECK_THROWS_WITH(pv::readPvcc(dir.file("bomb.pvcc")),
                      "camera file '" + dir.file("bomb.pvcc") + "' property CameraFocalDisk has an element with a bad index");
    pvtest::writeBytes(dir.file("1e9.pvcc"), pvcc("<Property name=\"X\"><Element index=\"1e9\" value=\"1\"/></Property>"));
    CHECK_THROWS_WITH(pv::readPvcc(dir.file("1e9.pvcc")), Contains("bad index"));
    // An index below the bound without a declared count still reads (ParaView always declares one).
    pvtest::writeBytes(dir.file("small.pvcc"), pvcc("<Property name=\"X\"><Element index=\"5\" value=\"1\"/></Property>"));
    CHECK(*pv::readPvcc(dir.file("small.pvcc")).position == pv::Vec3d{1, 2, 3});
    const std::string laughs = "<?xml version=\"1.0\"?>\n<!DOCTYPE r [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b \"&a;&a;&a;&a;&a;"
                               "&a;&a;&a;&a;&a;\">]>\n" + pvcc().substr(pvcc().find('\n') + 1);
    pvtest::writeBytes(dir.file("laughs.pvcc"), laughs);
    CHECK_THROWS_WITH(pv::readPvcc(dir.file("laughs.pvcc")), Contains("declares a DOCTYPE, which ParaView camera files never have"));
    // A gigabyte camera file took 3 GB; now its size refuses it (a sparse file: nothing is written).
    { std::ofstream(dir.file("huge.pvcc")); }
    fs::resize_file(dir.file("huge.pvcc"), std::uintmax_t(1) << 30);
    CHECK_THROWS_WITH(pv::readPvcc(dir.file("huge.pvcc")), Contains("is larger than 1 MiB, more than a camera file can need"));
    REQUIRE(::mkfifo(dir.file("fifo.pvcc").c_str(), 0600) == 0);
    CHECK_THROWS_WITH(pv::readPvcc(dir.file("fifo.pvcc")), Contains("it is a FIFO, not a regular file"));
    CHECK_THROWS_WITH(pv::readPvcc("/dev/zero"), Contains("it is a character device"));
    // File text in messages is cut short: a 100 kB value is not echoed whole.
    std::string text = pvcc();
    text.replace(text.find("value=\"3\""), 9, "value=\"" + std::string(100000, '7') + "x\"");
    pvtest::writeBytes(dir.file("long.pvcc"), text);
    try {
        pv::readPvcc(dir.file("long.pvcc"));
        FAIL("a value that is no number was read");
    } catch (const pv::Error& e) {
        CHECK_THAT(e.what(), Contains("not a finite number: '7777777777") && Contains("...'"));
        CHECK(std::string(e.what()).size() < 300);
    }
    // A value that underflows is a number (5e-324 was "not a finite number").
    text = pvcc();
    text.replace(text.find("value=\"3\""), 9, "value=\"5e-324\"");
    pvtest::writeBytes(dir.file("tiny.pvcc"), text);
    CHECK((*pv::readPvcc(dir.file("tiny.pvcc")).position)[2] == 5e-324);
}

TEST_CASE("camera motions that a float cannot hold are refused and leave the camera as it was", "[camera][hostile][policy]") {
    const pv::CameraSpec c = camera();
    // orbit 0 1e308 made the camera NaN (1e308 degrees overflow to Inf radians), pan 1e308 1e308 made it Inf.
    CHECK_THROWS_WITH(pv::orbit(c, 0, 1e308), "the orbit would move the camera beyond finite numbers");
    CHECK_THROWS_WITH(pv::pan(c, 1e308, 1e308), "the pan would move the camera beyond finite numbers");
    CHECK_THROWS_WITH(pv::pan(c, 1e39, 0), "the pan would move the camera beyond finite numbers");
    // Within float range but so far out that eye and focal point round together: no view direction is left.
    CHECK_THROWS_WITH(pv::pan(c, 1e37, 0), "the pan would bring the camera onto its focal point (no view direction left)");
    CHECK_THROWS_WITH(pv::dolly(c, 1e-300), "the zoom would move the camera beyond finite numbers");
    CHECK_THROWS_WITH(pv::dolly(c, 1e300), Contains("would bring the camera onto its focal point"));
    // Large but holdable motions work, and a full turn returns.
    const pv::CameraSpec turned = pv::orbit(c, 360 * 1000, 0);
    for (int a = 0; a < 3; ++a) CHECK((*turned.position)[a] == Approx((*c.position)[a]).margin(1e-9));
    CHECK(std::isfinite((*pv::pan(c, 1e6, -1e6).position)[0]));
}

TEST_CASE("a cancellation scope stops the library between slabs, and only its own thread's calls", "[core][hostile][policy]") {
    const pv::Grid v = pv::generate("tornado", {64, 64, 64}, 0);
    int polls = 0;
    {
        pv::CancelScope scope([&] { return ++polls >= 1; });
        CHECK_THROWS_AS(pv::deriveFields(v, pv::WChoice::parse("a")), pv::Cancelled);
        // Another thread's call does not see this thread's scope.
        auto other = std::async(std::launch::async, [&] { return pv::deriveFields(v, pv::WChoice::parse("a")).vUnit; });
        CHECK(other.get() > 0);
    }
    CHECK(polls == 1);
    pv::CancelScope never([] { return false; });
    CHECK_NOTHROW(pv::deriveFields(v, pv::WChoice::parse("a")));
}

TEST_CASE("one FrameRenderer rendering from 4 threads at once gives each the image it renders alone", "[render][hostile][policy]") {
    SECTION("in core") { pvtest::checkSharedAcrossThreads("cpu", false); }
    SECTION("paged") { pvtest::checkSharedAcrossThreads("cpu", true); }
}
