// pvcast's entry point: parse, check, run, and turn any failure into one line on stderr and a non-zero exit.
#include <cstdio>
#include <exception>
#include <string>

#include "cli/command_line.h"
#include "cli/file_roles.h"
#include "core/printable.h"

namespace {

// The one place errors reach the terminal: whatever a message quotes from a file (or a file name) is made
// printable here, so no byte of a hostile input can act on the user's terminal, and the message stays one line.
int fail(const std::string& message, int code) {
    std::fprintf(stderr, "pvcast: error: %s\n", pv::printable(message).c_str());
    return code;
}

}  // namespace

int main(int argc, char** argv) {
    pv::CommandLine cli;
    pv::Command cmd;
    try {
        cmd = cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // Help and --version print as CLI11 formats them; a real parse error is one line like every other error.
        if (e.get_exit_code() == 0) return cli.exit(e);
        return fail(std::string(e.what()) + " (see pvcast --help)", e.get_exit_code());
    }
    try {
        pv::checkFileRoles(cmd);
        return pv::runCommand(cmd);
    } catch (const std::bad_alloc&) {
        return fail("out of memory", 1);
    } catch (const std::exception& e) {
        return fail(e.what(), 1);
    }
}
