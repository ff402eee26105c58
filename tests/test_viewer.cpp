// Tests of `pvcast view` in its scripted mode under Xvfb, on lavapipe with the validation layers on: converged
// screenshots equal `pvcast render`, cameras and commands carry over, coarse frames come first. Without Xvfb
// or a presentable Vulkan surface the process exits 77, which CTest reports as skipped.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "converter/field_io.h"
#include "input/params.h"
#include "observer_fields.h"
#include "process_run.h"
#include "render/camera_file.h"
#include "render/png_write.h"

using Catch::Contains;
using pvtest::Run;
using pvtest::Scratch;

namespace {

// Small enough for a few seconds per run on two cores: Stuart at 48^3 in a 192x144 window.
const std::string kInput = "stuart --dims 48 48 48 --width 192 --height 144";
const std::string kLavapipe = " --backend vulkan --device llvmpipe";

std::string script(const Scratch& s, const std::string& text) {
    std::ofstream(s / "script.txt") << text;
    return s / "script.txt";
}

// An X server of the command's own, on a display the server picked itself: tests side by side never share one.
std::string xvfb() { return std::string(PV_SOURCE_DIR) + "/tests/own_xvfb.sh "; }

// `pvcast view` under its own Xvfb (tests/own_xvfb.sh) with validation on; a run that cannot open a window at all
// skips the binary.
Run view(const Scratch& s, const std::string& args) {
    return pvtest::runShell(s, xvfb() + std::string(PV_CLI_PATH) + " view " + args + " --validation");
}

void requireDisplay() {
    static bool checked = false;
    if (checked) return;
    Scratch s;
    if (pvtest::runShell(s, "command -v Xvfb >/dev/null && command -v xauth").status != 0) {
        std::cout << "SKIP: Xvfb is not installed (Debian: xvfb, xauth)" << std::endl;
        std::exit(77);
    }
    const Run r = view(s, "stuart --dims 8 8 8 --width 32 --height 32 --script " + script(s, "quit\n"));
    if (r.status != 0 && r.err.find("cannot open a window") != std::string::npos) {
        std::cout << "SKIP: no presentable Vulkan surface under Xvfb: " << r.err << std::endl;
        std::exit(77);
    }
    REQUIRE(r.err == "");
    REQUIRE(r.status == 0);
    checked = true;
}

std::vector<std::uint8_t> pixels(const std::string& png) {
    int w = 0, h = 0;
    return pv::readPng(png, w, h);
}

// Runs a command the viewer printed (`pvcast render ...`, its PNG named by the viewer) with this build's CLI, and
// requires its image, `rendered`, to equal the viewer's screenshot `shot` pixel for pixel.
void checkPrintedCommand(const Scratch& s, const std::string& cmd, const std::string& shot, const std::string& rendered) {
    REQUIRE(cmd.rfind("pvcast render ", 0) == 0);
    const Run printed = pvtest::runShell(s, std::string(PV_CLI_PATH) + cmd.substr(6) + " -q");
    REQUIRE(printed.status == 0);
    CHECK(pixels(shot) == pixels(rendered));
}

void requireSilentValidation(const Run& r) {
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(r.err == "");
    CHECK_THAT(r.out, Contains("validation layers on: no messages from the presenting device or the renderer"));
}

std::vector<std::string> lines(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::string> v;
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
}

}  // namespace

TEST_CASE("without a display, view says so in one line naming pvcast render", "[viewer]") {
    Scratch s;
    const Run r = pvtest::runShell(s, "env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(PV_CLI_PATH) + " view " + kInput);
    CHECK(r.status == 1);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_THAT(r.err, Contains("pvcast: error: cannot open a window: no display") && Contains("`pvcast render`"));
}

TEST_CASE("a bad script fails on its line before any window opens", "[viewer]") {
    Scratch s;
    const std::string file = script(s, "wait\norbitt 30\n");
    const Run r = pvtest::runShell(s, "env -u DISPLAY " + std::string(PV_CLI_PATH) + " view " + kInput + " --script " + file);
    CHECK(r.status == 1);
    CHECK(r.err == "pvcast: error: " + file + ":2: unknown event 'orbitt'\n");
}

// Without a display: the script is read, and its outputs checked, before any window opens.
Run noDisplay(const Scratch& s, const std::string& args) {
    return pvtest::runShell(s, "env -u DISPLAY -u WAYLAND_DISPLAY timeout 30 " + std::string(PV_CLI_PATH) + " view " + args);
}

void requireOneLine(const Run& r, const std::string& line) {
    INFO(r.err);
    CHECK(r.status == 1);
    CHECK(r.err == "pvcast: error: " + line + "\n");
}

TEST_CASE("scripts that are FIFOs, devices or directories, or too long, fail at once, naming the file", "[viewer][hostile]") {
    Scratch s;
    REQUIRE(::mkfifo((s / "fifo").c_str(), 0600) == 0);
    requireOneLine(noDisplay(s, kInput + " --script " + (s / "fifo")),
                   "cannot read script '" + (s / "fifo") + "': it is a FIFO, not a regular file");
    // A directory read as an empty script, and the window never quit.
    requireOneLine(noDisplay(s, kInput + " --script " + s.dir.string()),
                   "cannot read script '" + s.dir.string() + "': it is a directory, not a regular file");
    requireOneLine(noDisplay(s, kInput + " --script /dev/zero"),
                   "cannot read script '/dev/zero': it is a character device, not a regular file");
    { std::ofstream(s / "big.txt"); }
    std::filesystem::resize_file(s / "big.txt", std::uintmax_t(1) << 30);
    requireOneLine(noDisplay(s, kInput + " --script " + (s / "big.txt")),
                   "script '" + (s / "big.txt") + "' is larger than 16 MiB, more than a script can need; refusing");
    // A 10 MB line is refused with its first bytes, not echoed whole.
    const std::string file = script(s, "wait\norbit " + std::string(10'000'000, '1') + "\n");
    const Run r = noDisplay(s, kInput + " --script " + file);
    CHECK(r.status == 1);
    CHECK_THAT(r.err, Contains(file + ":2: the line is longer than 4096 bytes (it starts 'orbit 1111"));
    CHECK(r.err.size() < 400);
}

TEST_CASE("script motions that would leave float range are refused on their line", "[viewer][hostile]") {
    Scratch s;
    // orbit 0 1e308 made the camera NaN, and `wait` then spun at 100% CPU forever.
    std::string file = script(s, "orbit 0 1e308\nwait\n");
    requireOneLine(noDisplay(s, kInput + " --script " + file), file + ":1: the elevation must lie between -1e6 and 1e6, not 1e308");
    file = script(s, "pan 1e308 1e308\nwait\n");
    requireOneLine(noDisplay(s, kInput + " --script " + file), file + ":1: the pan to the right must lie between -1e6 and 1e6, not 1e308");
    file = script(s, "zoom 1e-300\n");
    requireOneLine(noDisplay(s, kInput + " --script " + file), file + ":1: the zoom factor must lie between 1e-6 and 1e6");
    file = script(s, "orbit 1e999\n");
    requireOneLine(noDisplay(s, kInput + " --script " + file), file + ":1: the azimuth must be a number, not '1e999'");
}

TEST_CASE("a script never writes onto the script, the camera file, the data or the frame log", "[viewer][hostile]") {
    Scratch s;
    pv::CameraSpec c;
    c.position = pv::Vec3d{3, -9, 4};
    c.target = pv::Vec3d{0, 0, 2};
    pv::writePvcc(s / "cam.pvcc", c);
    const std::string cam = pvtest::slurp(s / "cam.pvcc");
    REQUIRE(pvtest::pvcast(s, "convert moving-center --dims 12 12 12 -q -o " + (s / "in.pvb")).status == 0);
    const std::string pvb = pvtest::slurp(s / "in.pvb");
    const std::string self = s / "script.txt";
    struct Case {
        std::string step, victim, role;
    } cases[] = {{"screenshot", self, "the script"},          {"capture", self, "the script"},
                 {"save-camera", s / "cam.pvcc", "the camera file"}, {"print-command", s / "cam.pvcc", "the camera file"},
                 {"screenshot", s / "in.pvb", "the input"},   {"save-camera", s / "log.jsonl", ""}};
    for (const Case& k : cases) {
        INFO(k.step << " " << k.victim);
        const std::string file = script(s, "wait\n" + k.step + " " + k.victim + "\nquit\n");
        const std::string in = k.victim == s / "in.pvb" ? s / "in.pvb" : "stuart --dims 12 12 12";
        const Run r = noDisplay(s, in + " --camera " + (s / "cam.pvcc") + " --frame-log " + (s / "log.jsonl") + " --script " + file);
        if (k.role.empty())
            requireOneLine(r, file + ":2: --frame-log '" + (s / "log.jsonl") + "' and `save-camera` '" + k.victim +
                                  "' name the same file; each output needs its own");
        else
            requireOneLine(r, file + ":2: `" + k.step + "` '" + k.victim + "' is " + k.role + " '" + k.victim +
                                  "'; refusing to overwrite an input");
    }
    CHECK(pvtest::slurp(s / "cam.pvcc") == cam);
    CHECK(pvtest::slurp(s / "in.pvb") == pvb);
    CHECK_FALSE(std::filesystem::exists(s / "log.jsonl"));
}

TEST_CASE("a frame log that cannot be written fails the run, and a bad motion fails its line, never hangs", "[viewer][hostile]") {
    requireDisplay();
    Scratch s;
    // `--frame-log /dev/full` exited 0.
    Run r = view(s, kInput + " --backend cpu --frame-log /dev/full --script " + script(s, "wait\nframes 200\nquit\n"));
    CHECK(r.status == 1);
    CHECK_THAT(r.err, Contains("pvcast: error: cannot write '/dev/full': No space left on device"));
    // Zooming in by a million, three times, would put the eye on the focal point: refused on that line.
    const std::string file = script(s, "wait\nzoom 1e6\nzoom 1e6\nzoom 1e6\nzoom 1e6\nwait\nquit\n");
    r = view(s, kInput + " --backend cpu --script " + file);
    CHECK(r.status == 1);
    CHECK_THAT(r.err, Contains(file + ":") && Contains("the zoom would bring the camera onto its focal point"));
    // The log is published whole when the viewer ends, never before: a run that fails leaves none.
    r = view(s, kInput + " --backend cpu --frame-log " + (s / "log.jsonl") + " --script " + script(s, "wait\nload-camera " +
                                                                                                     (s / "none.pvcc") + "\n"));
    CHECK(r.status == 1);
    CHECK_THAT(r.err, Contains("cannot read camera file '" + (s / "none.pvcc") + "'"));
    CHECK_FALSE(std::filesystem::exists(s / "log.jsonl"));
    // `load-camera FIFO` hung the window in open().
    REQUIRE(::mkfifo((s / "fifo.pvcc").c_str(), 0600) == 0);
    r = view(s, kInput + " --backend cpu --script " + script(s, "wait\nload-camera " + (s / "fifo.pvcc") + "\nquit\n"));
    CHECK(r.status == 1);
    CHECK_THAT(r.err, Contains("cannot read camera file '" + (s / "fifo.pvcc") + "': it is a FIFO, not a regular file"));
}

TEST_CASE("view --camera FILE --screenshot equals render --camera FILE byte for byte", "[viewer]") {
    requireDisplay();
    Scratch s;
    pv::CameraSpec c;
    c.position = pv::Vec3d{3.5, -12.25, 6.0};
    c.target = pv::Vec3d{-1.5, 0.1, 2.0};
    c.fovDeg = 28;
    pv::writePvcc(s / "cam.pvcc", c);
    for (const std::string& backend : {kLavapipe, std::string(" --backend cpu")}) {
        const Run v = view(s, kInput + backend + " --camera " + (s / "cam.pvcc") + " --dvr on --screenshot " + (s / "view.png"));
        requireSilentValidation(v);
        const Run r = pvtest::pvcast(s, "render " + kInput + backend + " --camera " + (s / "cam.pvcc") + " --dvr on -q -o " +
                                            (s / "render.png"));
        REQUIRE(r.status == 0);
        CHECK(pixels(s / "view.png") == pixels(s / "render.png"));
    }
}

TEST_CASE("after a scripted orbit, the viewer's .pvcc and printed command render its screenshot", "[viewer]") {
    requireDisplay();
    Scratch s;
    const Run v = view(s, kInput + kLavapipe + " --colormap magma --script " +
                              script(s, "wait\norbit 40 15 8\nzoom 1.3\nset --color-by swirl --iterations 8\nscreenshot " +
                                            (s / "orbit.png") + "\nsave-camera " + (s / "orbit.pvcc") + "\nprint-command " +
                                            (s / "orbit.cmd") + "\nquit\n"));
    requireSilentValidation(v);
    // The viewer's camera file loads in render unchanged and gives the same frame.
    const Run r = pvtest::pvcast(s, "render " + kInput + kLavapipe + " --camera " + (s / "orbit.pvcc") +
                                        " --colormap magma --color-by swirl --iterations 8 -q -o " + (s / "render.png"));
    REQUIRE(r.status == 0);
    CHECK(pixels(s / "orbit.png") == pixels(s / "render.png"));
    // So does the command it printed, run as it stands.
    std::string cmd = lines(s / "orbit.cmd").at(0);
    REQUIRE(cmd.rfind("pvcast render stuart", 0) == 0);
    CHECK_THAT(cmd, Contains("--color-by swirl") && Contains("--colormap magma") && Contains("--iterations 8"));
    checkPrintedCommand(s, cmd, s / "orbit.png", s / "orbit.cmd.png");
}

TEST_CASE("with every frame parameter away from its default, the printed command renders the screenshot", "[viewer]") {
    requireDisplay();
    Scratch s;
    // One `set` with the table's example of every parameter the viewer lets change; the camera (vectors and fov)
    // comes from the examples too, so the frame differs from the default in everything at once.
    std::string set = "set";
    for (const pv::Param& p : pv::paramTable())
        if (p.viewerSettable && pv::takes(p, pv::kCmdView, pv::kFrontCli) && !p.example.empty()) {
            set += " " + p.cliName();
            for (const std::string& v : p.example) set += " " + v;
        }
    const Run v = view(s, kInput + kLavapipe + " --script " +
                              script(s, set + "\nscreenshot " + (s / "all.png") + "\nprint-command " + (s / "all.cmd") +
                                            "\nquit\n"));
    requireSilentValidation(v);
    const std::string cmd = lines(s / "all.cmd").at(0);
    INFO(cmd);
    for (const pv::Param& p : pv::paramTable())
        if (p.viewerSettable && pv::takes(p, pv::kCmdView, pv::kFrontCli) && !p.example.empty())
            CHECK_THAT(cmd, Contains(p.cliName() + " "));
    checkPrintedCommand(s, cmd, s / "all.png", s / "all.cmd.png");
}

TEST_CASE("raising the swirl threshold on Stuart removes the bifurcation line and keeps the corelines", "[viewer]") {
    requireDisplay();
    Scratch s;
    const Run v = view(s, kInput + kLavapipe + " --script " +
                              script(s, "screenshot " + (s / "all.png") + "\nset --min-swirl 0.5\nscreenshot " +
                                            (s / "cores.png") + "\nquit\n"));
    requireSilentValidation(v);
    REQUIRE(pvtest::pvcast(s, "render " + kInput + kLavapipe + " --show cores -q -o " + (s / "show-cores.png")).status == 0);
    REQUIRE(pvtest::pvcast(s, "render " + kInput + kLavapipe + " -q -o " + (s / "render.png")).status == 0);
    const auto all = pixels(s / "all.png"), cores = pixels(s / "cores.png");
    CHECK(all == pixels(s / "render.png"));
    // Exactly the corelines' pixels stay: the frame equals one drawn without bifurcation lines at all.
    CHECK(cores == pixels(s / "show-cores.png"));
    // and the pixels that went were the yellow line's.
    std::size_t gone = 0, yellow = 0;
    for (std::size_t i = 0; i < all.size(); i += 4)
        if (std::memcmp(&all[i], &cores[i], 4) != 0) ++gone, yellow += all[i] > all[i + 2] + 40 && all[i + 1] > all[i + 2] + 40;
    CHECK(gone > 100);
    CHECK(yellow == gone);
}

TEST_CASE("a change shows a coarse frame at once, then refines to the exact one", "[viewer]") {
    requireDisplay();
    Scratch s;
    const Run v = view(s, kInput + kLavapipe + " --coarse-stride 8 --frame-log " + (s / "frames.jsonl") + " --script " +
                              script(s, "wait\nset --min-swirl 0.5\ncapture " + (s / "coarse.png") + "\nwait\ncapture " +
                                            (s / "exact.png") + "\nscreenshot " + (s / "frame.png") + "\nquit\n"));
    requireSilentValidation(v);
    const std::vector<std::string> log = lines(s / "frames.jsonl");
    // The frame the change was first shown in: an interaction frame of the coarsest pass, not converged; the first
    // converged frame after it ran every pass of the schedule.
    std::size_t change = 0;
    for (std::size_t i = 1; i < log.size() && !change; ++i)
        if (log[i].find("\"interaction\": true") != std::string::npos) change = i;
    REQUIRE(change > 0);
    CHECK_THAT(log[change], Contains("\"pass\": 1, \"passes\": 10, \"stride\": 8") && Contains("\"converged\": false"));
    std::size_t done = change;
    while (done < log.size() && log[done].find("\"converged\": true") == std::string::npos) ++done;
    REQUIRE(done < log.size());
    CHECK(done > change);
    CHECK_THAT(log[done], Contains("\"pass\": 10, \"passes\": 10") && Contains("converged_s"));
    // The window showed the coarse frame, then the exact one: the captures differ where the frame does.
    CHECK(pixels(s / "coarse.png") != pixels(s / "exact.png"));
}

TEST_CASE("a series plays: time and play show the steps render --time gives, the log and overlay follow", "[viewer]") {
    requireDisplay();
    Scratch s;
    // The tornado at three values of its time parameter, converted as a series with w = Da.
    for (int k = 0; k < 3; ++k)
        REQUIRE(pvtest::pvcast(s, "generate tornado --dims 24 24 24 --time " + std::to_string(20 * k) + " -q -o " +
                                      (s / ("t" + std::to_string(k) + ".nhdr"))).status == 0);
    REQUIRE(pvtest::pvcast(s, "convert '" + (s / "t*.nhdr") + "' --series --dt 20 --w Da -q -o " + (s / "t.pvb")).status == 0);
    const std::string in = (s / "t.pvb") + " --width 96 --height 72";
    const Run v = view(s, in + kLavapipe + " --frame-log " + (s / "frames.jsonl") + " --script " +
                              script(s, "time 19\nscreenshot " + (s / "step1.png") + "\nplay 1\nscreenshot " + (s / "step2.png") +
                                            "\nplay 1\nwait\ncapture " + (s / "window.png") + "\nprint-command " +
                                            (s / "cmd") + "\nquit\n"));
    requireSilentValidation(v);
    for (int k : {1, 2}) {
        const std::string png = s / ("render" + std::to_string(k) + ".png");
        REQUIRE(pvtest::pvcast(s, "render " + in + kLavapipe + " --time " + std::to_string(20 * k) + " -q -o " + png).status == 0);
        CHECK(pixels(s / ("step" + std::to_string(k) + ".png")) == pixels(png));
    }
    CHECK(pixels(s / "step1.png") != pixels(s / "step2.png"));
    // Playing past the last step wraps to the first; the printed command names the step's time.
    const std::vector<std::string> log = lines(s / "frames.jsonl");
    REQUIRE(!log.empty());
    CHECK_THAT(log.back(), Contains("\"time\": 0") && Contains("\"step\": 0"));
    CHECK_THAT(lines(s / "cmd").at(0), Contains("--time 0"));
    // Bad times fail the script on their line.
    const Run late = view(s, in + kLavapipe + " --script " + script(s, "time 41\nquit\n"));
    CHECK(late.status == 1);
    CHECK_THAT(late.err, Contains("script.txt:1: --time 41 lies outside the series' t = 0 .. 40"));
}

// Snapshots of the steady vortex a turning, drifting observer sees (tests/observer_fields.h, as test_observer_cli
// uses), small enough for a few seconds per recompute: five steps of 24^3 at dt 0.05.
std::string turningSeries(const Scratch& s) {
    const pvtest::TurningVortex f;
    for (int k = 0; k < 5; ++k) pv::writeNrrd(s / ("tv-" + std::to_string(k) + ".nhdr"), f.sample(k * 0.05, {24, 24, 24}));
    return "'" + (s / "tv-*.nhdr") + "' --series --dt 0.05 --time 0.1 --observer optimal --width 128 --height 96";
}

TEST_CASE("a live observer radius recomputes the fields in the background and shows render's frame at that radius", "[viewer]") {
    requireDisplay();
    Scratch s;
    const std::string in = turningSeries(s);
    for (const std::string& backend : {std::string(" --backend cpu"), kLavapipe}) {
        INFO(backend);
        // The second `set` supersedes the first while its recompute runs (it started a frame before): radius 4's
        // fields are dropped, radius 3's are shown.
        const Run v = view(s, in + backend + " --script " +
                                  script(s, "wait\nscreenshot " + (s / "r2.png") + "\nset --observer-radius 4\n"
                                            "set --observer-radius 3\nwait\nscreenshot " + (s / "r3.png") +
                                            "\nprint-command " + (s / "r3.cmd") + "\nquit\n"));
        requireSilentValidation(v);
        for (int r : {2, 3}) {
            const std::string png = s / ("render" + std::to_string(r) + ".png");
            REQUIRE(pvtest::pvcast(s, "render " + in + backend + " --observer-radius " + std::to_string(r) + " -q -o " + png)
                        .status == 0);
            CHECK(pixels(s / ("r" + std::to_string(r) + ".png")) == pixels(png));
        }
        // The cores moved, and the printed command names the radius shown and renders the frame.
        CHECK(pixels(s / "r2.png") != pixels(s / "r3.png"));
        const std::string cmd = lines(s / "r3.cmd").at(0);
        CHECK_THAT(cmd, Contains("--observer optimal --observer-radius 3"));
        checkPrintedCommand(s, cmd, s / "r3.png", s / "r3.cmd.png");
    }
}

TEST_CASE("a container refuses a live observer radius in one line, naming the convert that makes another", "[viewer]") {
    requireDisplay();
    Scratch s;
    const pvtest::TurningVortex f;
    for (int k = 0; k < 3; ++k) pv::writeNrrd(s / ("tv-" + std::to_string(k) + ".nhdr"), f.sample(k * 0.05, {16, 16, 16}));
    REQUIRE(pvtest::pvcast(s, "convert '" + (s / "tv-*.nhdr") + "' --series --dt 0.05 --observer optimal -q -o " +
                                  (s / "tv.pvb")).status == 0);
    const std::string file = script(s, "wait\nset --observer-radius 3\nquit\n");
    const Run r = view(s, (s / "tv.pvb") + " --width 64 --height 48 --backend cpu --script " + file);
    INFO(r.err);
    CHECK(r.status == 1);
    CHECK(r.err == "pvcast: error: " + file + ":2: --observer-radius cannot change here: a container's fields were "
                   "computed when it was converted; convert the snapshots again with --observer-radius 3, or view them "
                   "as they are (--series)\n");
    // Frame parameters still change there, and setting the radius it was opened with is no change.
    const Run ok = view(s, (s / "tv.pvb") + " --width 64 --height 48 --backend cpu --script " +
                               script(s, "wait\nset --observer-radius 2 --min-swirl 0.1\nwait\nquit\n"));
    requireSilentValidation(ok);
}

TEST_CASE("ParaView reads the viewer's camera file back", "[paraview]") {
    requireDisplay();
    Scratch s;
    if (pvtest::runShell(s, "command -v pvpython").status != 0) {
        std::cout << "SKIP: pvpython is not installed (Debian: paraview)" << std::endl;
        std::exit(77);
    }
    const Run v = view(s, kInput + " --backend cpu --script " +
                              script(s, "orbit 35 20 3\nsave-camera " + (s / "c.pvcc") + "\nquit\n"));
    requireSilentValidation(v);
    const pv::CameraSpec c = pv::readPvcc(s / "c.pvcc");
    const Run pv = pvtest::runShell(s, xvfb() + "pvpython " + std::string(PV_SOURCE_DIR) + "/tests/pvcc_paraview.py " + (s / "c.pvcc"));
    INFO(pv.err);
    REQUIRE(pv.status == 0);
    std::istringstream in(pv.out);
    std::string name;
    double x[3];
    int seen = 0;
    while (in >> name >> x[0] >> x[1] >> x[2]) {
        const pv::Vec3d want = name == "CameraPosition" ? *c.position : name == "CameraFocalPoint" ? *c.target : c.up;
        for (int a = 0; a < 3; ++a) CHECK(x[a] == Approx(want[a]).epsilon(1e-12).margin(1e-12));
        ++seen;
    }
    CHECK(seen == 3);
}
