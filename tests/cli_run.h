// Running the real pvcast binary from tests: scratch directories, captured stdout/stderr, the one-line-error check.
#pragma once
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace pvtest {

struct Run {
    int status;
    std::string err, out;
};

// A scratch directory per test case, removed afterwards.
struct Scratch {
    std::filesystem::path dir;
    Scratch() {
        dir = std::filesystem::temp_directory_path() /
              ("pvcast-cli-" + std::to_string(::getpid()) + "-" + std::to_string(counter()++));
        std::filesystem::create_directories(dir);
    }
    ~Scratch() {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
    std::string operator/(const std::string& name) const { return (dir / name).string(); }
    std::size_t fileCount() const {
        return std::size_t(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()));
    }
    static int& counter() {
        static int c = 0;
        return c;
    }
};

inline std::string slurp(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

// Runs `pvcast ARGS` through the shell (ARGS may quote), stdin from /dev/null; exit status -1 when it died of a signal.
inline Run pvcast(const Scratch& s, const std::string& args, const std::string& cli = PV_CLI_PATH) {
    std::string cmd = cli + " " + args + " >" + (s / "stdout.txt") + " 2>" + (s / "stderr.txt") + " </dev/null";
    int rc = std::system(cmd.c_str());
    Run r{WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(s / "stderr.txt"), slurp(s / "stdout.txt")};
    std::filesystem::remove(s / "stdout.txt");
    std::filesystem::remove(s / "stderr.txt");
    return r;
}

inline void writeFloats(const std::string& path, const std::vector<float>& v) {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(float)));
}

// One line on stderr, naming the problem, non-zero exit.
inline void requireCleanFailure(const Run& r, const std::string& mentions) {
    INFO("stderr: " << r.err);
    REQUIRE(r.status > 0);
    REQUIRE(r.err.rfind("pvcast: error: ", 0) == 0);
    REQUIRE(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    REQUIRE(r.err.find(mentions) != std::string::npos);
}

}  // namespace pvtest
