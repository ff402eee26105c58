// Unlucky and hostile use of the CLI: special files in and out, outputs naming inputs, signals, absurd options.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "cli_run.h"

namespace fs = std::filesystem;
using pvtest::Run;
using pvtest::bounded;
using pvtest::Scratch;
using pvtest::requireCleanFailure;
using pvtest::slurp;

namespace {

bool isFifo(const std::string& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 && S_ISFIFO(st.st_mode);
}

// Starts a process with stdout and stderr on /dev/null (posix_spawn: no fork of this threaded test process).
pid_t spawn(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t io;
    posix_spawn_file_actions_init(&io);
    posix_spawn_file_actions_addopen(&io, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&io, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid = -1;
    if (posix_spawn(&pid, argv[0], &io, nullptr, argv.data(), environ) != 0) pid = -1;
    posix_spawn_file_actions_destroy(&io);
    return pid;
}

std::vector<std::string> temporaries(const Scratch& s) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(s.dir))
        if (e.path().filename().string().find(".tmp-") != std::string::npos) out.push_back(e.path().string());
    return out;
}

}  // namespace

TEST_CASE("FIFOs, directories and devices as inputs are refused at once, by every reader", "[cli][hostile]") {
    Scratch s;
    for (const char* name : {"fifo", "fifo.raw", "fifo.nhdr", "fifo.vtk", "fifo.vti", "fifo.vdb", "fifo.txt", "fifo.pvb"})
        REQUIRE(::mkfifo((s / name).c_str(), 0600) == 0);
    const std::string fifoMessage = "it is a FIFO, not a regular file";
    requireCleanFailure(bounded(s, "render " + (s / "fifo.raw") + " --dims 8 8 8 -o " + (s / "x.png")), fifoMessage);
    for (const char* name : {"fifo", "fifo.nhdr", "fifo.vtk", "fifo.vti", "fifo.vdb", "fifo.txt", "fifo.pvb"}) {
        INFO(name);
        requireCleanFailure(bounded(s, "info " + (s / name)), "'" + (s / name) + "': " + fifoMessage);
        requireCleanFailure(bounded(s, "convert " + (s / name) + " -o " + (s / "x.pvb")), fifoMessage);
    }
    // A NRRD header whose detached data file is a FIFO, a w file, frames and a frame list that are FIFOs.
    std::ofstream(s / "h.nhdr") << "NRRD0004\ntype: float\ndimension: 4\nsizes: 3 4 4 4\nencoding: raw\nendian: little\n"
                                   "data file: fifo\n";
    requireCleanFailure(bounded(s, "info " + (s / "h.nhdr")), "'" + (s / "fifo") + "': " + fifoMessage);
    pvtest::writeFloats(s / "v.raw", std::vector<float>(8 * 8 * 8 * 3, 1.f));
    requireCleanFailure(bounded(s, "extract " + (s / "v.raw") + " --dims 8 8 8 --w " + (s / "fifo") + " -o " + (s / "x.vtk")),
                        fifoMessage);
    pvtest::writeFloats(s / "f0.raw", std::vector<float>(8 * 8 * 2, 1.f));
    requireCleanFailure(bounded(s, "convert --time-series " + (s / "f0.raw") + "," + (s / "fifo.raw") +
                                       " --components 2 --dims 8 8 1 -o " + (s / "x.pvb")),
                        fifoMessage);
    requireCleanFailure(bounded(s, "convert --time-series @" + (s / "fifo") + " -o " + (s / "x.pvb")),
                        "cannot open frame list '" + (s / "fifo") + "': " + fifoMessage);
    // Not a FIFO, but no more a data set: a directory and a character device.
    requireCleanFailure(bounded(s, "info " + s.dir.string() + "/ --dims 8 8 8"), "it is a directory, not a regular file");
    requireCleanFailure(bounded(s, "render /dev/zero --dims 8 8 8 -o " + (s / "x.png")),
                        "'/dev/zero': it is a character device, not a regular file");
    CHECK_FALSE(fs::exists(s / "x.png"));
    CHECK_FALSE(fs::exists(s / "x.pvb"));
    for (const char* name : {"fifo", "fifo.raw", "fifo.pvb"}) CHECK(isFifo(s / name));
}

TEST_CASE("a FIFO or a character device as output is written in place, never replaced", "[cli][hostile]") {
    Scratch s;
    REQUIRE(::mkfifo((s / "out.png").c_str(), 0600) == 0);
    std::string got;
    std::thread reader([&] {
        const int fd = ::open((s / "out.png").c_str(), O_RDONLY);  // blocks until pvcast (or the fallback) opens
        char buf[4096];
        for (ssize_t n; fd >= 0 && (n = ::read(fd, buf, sizeof buf)) > 0;) got.append(buf, std::size_t(n));
        if (fd >= 0) ::close(fd);
    });
    Run r = bounded(s, "render stuart --dims 16 16 16 --width 24 --height 16 -q -o " + (s / "out.png"));
    // Unblock the reader should pvcast never have opened the FIFO (a regression): it then sees an empty stream.
    const int unblock = ::open((s / "out.png").c_str(), O_WRONLY | O_NONBLOCK);
    if (unblock >= 0) ::close(unblock);
    reader.join();
    INFO(r.err);
    CHECK(r.status == 0);
    REQUIRE(got.size() > 8);
    CHECK(got.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
    CHECK(isFifo(s / "out.png"));
    CHECK(temporaries(s).empty());
    // A container is read back and its header written last: it needs a regular file.
    requireCleanFailure(bounded(s, "convert stuart --dims 16 16 16 -o " + (s / "out.png")),
                        "a .pvb container must be a regular file");
    CHECK(isFifo(s / "out.png"));

    // A character device: /dev/null's own numbers, made here (mknod needs root; elsewhere this part is skipped).
    if (::mknod((s / "null").c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0) {
        Run d = bounded(s, "render stuart --dims 16 16 16 --width 24 --height 16 -q -o " + (s / "null"));
        INFO(d.err);
        CHECK(d.status == 0);
        struct stat st {};
        REQUIRE(::stat((s / "null").c_str(), &st) == 0);
        CHECK(S_ISCHR(st.st_mode));
        CHECK(temporaries(s).empty());
    } else {
        WARN("mknod failed (not root?): the character-device case was not run");
    }
    requireCleanFailure(bounded(s, "render stuart --dims 16 16 16 -o " + s.dir.string()), "it is a directory");
}

TEST_CASE("an output through a symlink replaces the file it names, and the link stays", "[cli][hostile]") {
    Scratch s;
    std::ofstream(s / "real.png") << "old";
    fs::create_symlink(s / "real.png", s / "link.png");
    Run r = bounded(s, "render stuart --dims 16 16 16 --width 24 --height 16 -q -o " + (s / "link.png"));
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(fs::is_symlink(s / "link.png"));
    CHECK(slurp(s / "real.png").compare(1, 3, "PNG") == 0);
    CHECK(temporaries(s).empty());
}

TEST_CASE("an output that is an input, or another output, is refused before any work", "[cli][hostile]") {
    Scratch s;
    REQUIRE(bounded(s, "convert moving-center --dims 16 16 16 -q -o " + (s / "mc.pvb")).status == 0);
    const std::string original = slurp(s / "mc.pvb");
    fs::create_symlink(s / "mc.pvb", s / "sym.vtk");
    fs::create_hard_link(s / "mc.pvb", s / "hard.vtk");
    for (const char* out : {"mc.pvb", "sym.vtk", "hard.vtk"})
        requireCleanFailure(bounded(s, "extract " + (s / "mc.pvb") + " -o " + (s / out)),
                            "-o '" + (s / out) + "' is the input '" + (s / "mc.pvb") + "'; refusing to overwrite an input");
    requireCleanFailure(bounded(s, "convert stuart --dims 16 16 16 -o " + (s / "a.pvb") + " --export-nanovdb " + (s / "./a.pvb")),
                        "name the same file");
    requireCleanFailure(bounded(s, "render " + (s / "mc.pvb") + " -o " + (s / "i.png") + " --stats-json " + (s / "i.png")),
                        "-o '" + (s / "i.png") + "' and --stats-json '" + (s / "i.png") + "' name the same file");
    pvtest::writeFloats(s / "v.raw", std::vector<float>(8 * 8 * 8 * 3, 1.f));
    pvtest::writeFloats(s / "w.raw", std::vector<float>(8 * 8 * 8 * 3, 2.f));
    requireCleanFailure(bounded(s, "extract " + (s / "v.raw") + " --dims 8 8 8 --w " + (s / "w.raw") + " -o " + (s / "w.raw")),
                        "is the w file");
    // An input only a reader finds (a NRRD header's data file, here under a name convert may write) is guarded where
    // the output is published.
    REQUIRE(bounded(s, "generate moving-center --dims 16 16 16 -q -o " + (s / "g.nhdr")).status == 0);
    fs::rename(s / "g.raw", s / "g-data.pvb");
    std::string header = slurp(s / "g.nhdr");
    header.replace(header.find("data file: g.raw"), std::string("data file: g.raw").size(), "data file: g-data.pvb");
    std::ofstream(s / "g.nhdr", std::ios::binary) << header;
    const std::string data = slurp(s / "g-data.pvb");
    requireCleanFailure(bounded(s, "convert " + (s / "g.nhdr") + " -o " + (s / "g-data.pvb")),
                        "cannot write '" + (s / "g-data.pvb") + "': it is an input of this command");
    CHECK(slurp(s / "g-data.pvb") == data);
    CHECK(slurp(s / "mc.pvb") == original);
    CHECK(temporaries(s).empty());
}

TEST_CASE("SIGINT, SIGTERM and SIGHUP during a conversion leave no temporary file", "[cli][hostile]") {
    Scratch s;
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
        INFO("signal " << sig);
        const std::string out = s / "big.pvb";
        const pid_t pid = spawn({PV_CLI_PATH, "convert", "tornado", "--dims", "128", "128", "128", "-q", "-o", out});
        REQUIRE(pid > 0);
        // Wait until the container's temporary holds data (the writer's placeholder header): mid-conversion.
        bool writing = false;
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
        while (!writing && std::chrono::steady_clock::now() < deadline) {
            for (const std::string& t : temporaries(s)) {
                std::error_code ec;
                writing = writing || fs::file_size(t, ec) > 0;
            }
            if (!writing) std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        CHECK(writing);
        ::kill(pid, sig);
        int status = 0;
        REQUIRE(::waitpid(pid, &status, 0) == pid);
        CHECK(WIFSIGNALED(status));
        CHECK(WTERMSIG(status) == sig);  // it still dies of the signal, as the shell expects
        CHECK(temporaries(s).empty());
        CHECK_FALSE(fs::exists(out));
    }
}

TEST_CASE("absurd option values are refused with one line naming the option", "[cli][hostile]") {
    Scratch s;
    const std::string png = " -o " + (s / "x.png");
    requireCleanFailure(bounded(s, "frobnicate stuart"), "unknown subcommand 'frobnicate'");
    requireCleanFailure(bounded(s, "render stuart --vram-budget 1e30" + png), "--vram-budget: must be a positive number");
    requireCleanFailure(bounded(s, "render stuart --vram-budget nan" + png), "got nan");
    requireCleanFailure(bounded(s, "render stuart --host-cache nan" + png), "--host-cache");
    requireCleanFailure(bounded(s, "render stuart --host-cache -1" + png), "--host-cache");
    requireCleanFailure(bounded(s, "render stuart --radius nan" + png), "--radius: must be a positive number of world units");
    requireCleanFailure(bounded(s, "convert stuart --radius nan -o " + (s / "x.pvb")), "--radius");
    requireCleanFailure(bounded(s, "convert stuart --dims 16 16 16 --radius 1e12 -o " + (s / "x.pvb")),
                        "--radius 1e+12 is larger than the whole domain");
    requireCleanFailure(bounded(s, "render stuart --dims 16 16 16 --radius 1e8" + png), "larger than the whole domain");
    requireCleanFailure(bounded(s, "render stuart --camera-position nan 0 0" + png), "--camera-position: must be three finite numbers of world units, got nan");
    requireCleanFailure(bounded(s, "render stuart --dims 1e30 8 8" + png), "--dims");
    requireCleanFailure(bounded(s, "convert stuart --level 99 -o " + (s / "x.pvb")), "--level");
    requireCleanFailure(bounded(s, "render --width abc stuart" + png), "--width");
    REQUIRE(bounded(s, "convert stuart --dims 16 16 16 -q -o " + (s / "s.pvb")).status == 0);
    requireCleanFailure(bounded(s, "convert " + (s / "s.pvb") + " -o " + (s / "t.pvb")),
                        "is a .pvb container, which is converter output, not input");
    CHECK(s.fileCount() == 1);
}

TEST_CASE("bytes of a file never reach the terminal raw: escapes and control characters are escaped", "[cli][hostile]") {
    Scratch s;
    std::ofstream(s / "evil.nhdr") << "NRRD0004\ndimension: 3\nsizes: 2 2 2\ntype: \x1b[2J\x1b]0;owned\x07\x9b" << std::string(500, 'x') << "\n";
    Run r = bounded(s, "info " + (s / "evil.nhdr"));
    requireCleanFailure(r, "unknown NRRD type '\\x1b[2j\\x1b]0;owned\\x07\\x9b");
    CHECK(r.err.find('\x1b') == std::string::npos);
    CHECK(r.err.find('\x07') == std::string::npos);
    CHECK(r.err.size() < 300);  // the quoted content is cut short
    // A file name carrying an escape is shown escaped too; valid UTF-8 names stay readable.
    const std::string evilName = s / "a\x1b[31mb.raw";
    pvtest::writeFloats(evilName, std::vector<float>(5, 1.f));
    Run n = bounded(s, "info '" + evilName + "' --dims 8 8 8");
    requireCleanFailure(n, "a\\x1b[31mb.raw");
    const std::string utf8 = s / "Str\xc3\xb6mung.raw";
    pvtest::writeFloats(utf8, std::vector<float>(5, 1.f));
    requireCleanFailure(bounded(s, "info '" + utf8 + "' --dims 8 8 8"), "Str\xc3\xb6mung.raw");
}
