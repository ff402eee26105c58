// pvcast's entry point: parse, run, and turn any failure into one line on stderr and a non-zero exit.
#include <cstdio>
#include <exception>

#include "cli/command_line.h"

int main(int argc, char** argv) {
    pv::CommandLine cli;
    pv::Command cmd;
    try {
        cmd = cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return cli.exit(e);
    }
    try {
        return pv::runCommand(cmd);
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "pvcast: error: out of memory\n");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pvcast: error: %s\n", e.what());
    }
    return 1;
}
