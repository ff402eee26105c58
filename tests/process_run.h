// Running pvcast (or any command) from a test: exit status, stdout and stderr, in a scratch directory.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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
    ~Scratch() { std::filesystem::remove_all(dir); }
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

// Runs `command` through the shell with stdin from /dev/null.
inline Run runShell(const Scratch& s, const std::string& command) {
    std::string cmd = command + " >" + (s / "stdout.txt") + " 2>" + (s / "stderr.txt") + " </dev/null";
    int rc = std::system(cmd.c_str());
    Run r{WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(s / "stderr.txt"), slurp(s / "stdout.txt")};
    std::filesystem::remove(s / "stdout.txt");
    std::filesystem::remove(s / "stderr.txt");
    return r;
}

#ifdef PV_CLI_PATH
inline Run pvcast(const Scratch& s, const std::string& args) { return runShell(s, std::string(PV_CLI_PATH) + " " + args); }
#endif

}  // namespace pvtest
