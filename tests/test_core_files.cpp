// The core's file safety: printable messages, the signal-safe temp registry, input opens, AtomicFile's targets.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/atomic_file.h"
#include "core/cleanup.h"
#include "core/error.h"
#include "core/files.h"
#include "core/printable.h"
#include "test_bytes.h"

namespace fs = std::filesystem;
using Catch::Contains;
using pvtest::TempDir;

TEST_CASE("printable escapes what could drive a terminal and keeps text", "[core][hostile]") {
    CHECK(pv::printable("plain text: 0.5 (x, y)") == "plain text: 0.5 (x, y)");
    CHECK(pv::printable("\x1b[2J") == "\\x1b[2J");
    CHECK(pv::printable("a\nb\tc\rd\x7f") == "a\\nb\\tc\\x0dd\\x7f");
    CHECK(pv::printable("Str\xc3\xb6mung \xe2\x86\x92 \xf0\x9f\x8c\x80") == "Str\xc3\xb6mung \xe2\x86\x92 \xf0\x9f\x8c\x80");
    CHECK(pv::printable("\xc2\x9b" "31m") == "\\xc2\\x9b31m");  // U+009B, the C1 CSI
    CHECK(pv::printable("\x9b\xff\xc3") == "\\x9b\\xff\\xc3");    // stray and truncated bytes
    CHECK(pv::printable("\xc0\xaf\xed\xa0\x80") == "\\xc0\\xaf\\xed\\xa0\\x80");  // overlong, surrogate
    CHECK(pv::shown(std::string(100, 'x'), 10) == "xxxxxxxxxx...");
    CHECK(pv::shown("\xc3\xb6\xc3\xb6\xc3\xb6", 3) == "\xc3\xb6...");  // never cut inside a character
}

TEST_CASE("inputs must be regular files, and are known as open inputs while open", "[core][hostile]") {
    TempDir dir;
    pvtest::writeBytes(dir.file("f"), "data");
    REQUIRE(::mkfifo(dir.file("p").c_str(), 0600) == 0);
    REQUIRE_THROWS_WITH(pv::openInputFile(dir.file("p")), Contains("it is a FIFO, not a regular file"));
    REQUIRE_THROWS_WITH(pv::openInputFile(dir.path.string()), Contains("it is a directory"));
    REQUIRE_THROWS_WITH(pv::openInputFile(dir.file("missing")), Contains("No such file"));
    const auto id = pv::fileIdOf(dir.file("f"));
    REQUIRE(id);
    CHECK_FALSE(pv::isOpenInput(*id));
    {
        pv::InputFd a(dir.file("f")), b(dir.file("f"));
        CHECK(pv::isOpenInput(*id));
    }
    CHECK_FALSE(pv::isOpenInput(*id));
    fs::create_hard_link(dir.file("f"), dir.file("g"));
    CHECK(pv::sameFile(dir.file("f"), dir.file("g")));
    CHECK_FALSE(pv::sameFile(dir.file("f"), dir.file("missing")));
    const std::size_t avail = pv::availableMemoryBytes();
    CHECK(avail > (std::size_t(1) << 20));
    CHECK(avail <= std::size_t(::sysconf(_SC_PHYS_PAGES)) * std::size_t(::sysconf(_SC_PAGESIZE)));
}

TEST_CASE("AtomicFile refuses directories and open inputs, writes FIFOs in place", "[core][io][hostile]") {
    TempDir dir;
    REQUIRE_THROWS_WITH(pv::AtomicFile(dir.path.string()), Contains("it is a directory"));
    pvtest::writeBytes(dir.file("in"), "keep me");
    {
        pv::InputFd open(dir.file("in"));
        REQUIRE_THROWS_WITH(pv::writeFileAtomically(dir.file("in"), "x"), Contains("it is an input of this command"));
        // Opened after the output was created: caught before the rename.
        pv::AtomicFile late(dir.file("late"));
        late.write("x", 1);
        fs::rename(dir.file("in"), dir.file("late"));
        REQUIRE_THROWS_WITH(late.commit(), Contains("it is an input of this command"));
    }
    CHECK(pvtest::readBytes(dir.file("late")) == "keep me");
    REQUIRE(::mkfifo(dir.file("p").c_str(), 0600) == 0);
    { pv::AtomicFile probe(dir.file("p")); }  // a probe never opens the FIFO (that would block)
    std::string got;
    std::thread reader([&] {
        std::ifstream in(dir.file("p"));  // blocks until the writer opens its end
        std::getline(in, got);
    });
    std::string error;
    try {
        pv::writeFileAtomically(dir.file("p"), "through the pipe");
    } catch (const pv::Error& e) {
        error = e.what();
        const int unblock = ::open(dir.file("p").c_str(), O_WRONLY | O_NONBLOCK);  // the reader then sees EOF
        if (unblock >= 0) ::close(unblock);
    }
    reader.join();
    CHECK(error.empty());
    CHECK(got == "through the pipe");
    struct stat st {};
    REQUIRE(::stat(dir.file("p").c_str(), &st) == 0);
    CHECK(S_ISFIFO(st.st_mode));
}

// The child side of the signal test: this test binary again, running the hidden test below, which leaves a
// guarded file and a half-written AtomicFile and then raises the signal it is given (spawned, not forked: a fork
// of this threaded process may deadlock in the child).
TEST_CASE("signal child: raise with a guarded path and an unfinished AtomicFile", "[.signal-child]") {
    const char* dir = std::getenv("PVCAST_SIGNAL_DIR");
    const char* sig = std::getenv("PVCAST_SIGNAL");
    REQUIRE((dir && sig));
    // The test harness catches fatal signals itself; the child stands for pvcast, which leaves them default.
    for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE}) ::signal(s, SIG_DFL);
    struct rlimit none {};
    ::setrlimit(RLIMIT_CORE, &none);  // SIGQUIT's default action dumps core: not here
    pv::TempPathGuard g(std::string(dir) + "/render.pvb");
    pvtest::writeBytes(g.path(), "a container a render made");
    pv::AtomicFile f(std::string(dir) + "/out.bin");
    f.write("half", 4);
    std::fflush(f.file());
    ::raise(std::atoi(sig));  // while the guard and the half-written file are alive
    FAIL("the signal did not end the process");
}

TEST_CASE("temporary paths are removed on fatal signals, and the process still dies of them", "[core][hostile]") {
    TempDir dir;
    for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE}) {
        INFO("signal " << sig);
        const std::string env1 = "PVCAST_SIGNAL_DIR=" + dir.path.string(), env2 = "PVCAST_SIGNAL=" + std::to_string(sig);
        char self[] = "/proc/self/exe", test[] = "[.signal-child]";
        char* argv[] = {self, test, nullptr};
        char* envp[] = {const_cast<char*>(env1.c_str()), const_cast<char*>(env2.c_str()), nullptr};
        posix_spawn_file_actions_t io;
        posix_spawn_file_actions_init(&io);
        posix_spawn_file_actions_addopen(&io, 1, "/dev/null", O_WRONLY, 0);
        pid_t pid = -1;
        REQUIRE(posix_spawn(&pid, self, &io, nullptr, argv, envp) == 0);
        posix_spawn_file_actions_destroy(&io);
        int status = 0;
        REQUIRE(::waitpid(pid, &status, 0) == pid);
        CHECK(WIFSIGNALED(status));
        CHECK(WTERMSIG(status) == sig);
        CHECK(fs::is_empty(dir.path));  // neither the guarded file nor the AtomicFile's temporary is left
    }
    // A released guard keeps its file; an unreleased one removes it at scope exit.
    {
        pv::TempPathGuard keep(dir.file("keep"));
        pvtest::writeBytes(keep.path(), "x");
        keep.release();
        pv::TempPathGuard drop(dir.file("drop"));
        pvtest::writeBytes(drop.path(), "x");
    }
    CHECK(fs::exists(dir.file("keep")));
    CHECK_FALSE(fs::exists(dir.file("drop")));
}
