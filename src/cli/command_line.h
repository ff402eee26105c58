// Parses pvcast's command line (CLI11, its options made from the parameter table) into a Command that the
// subcommands run and tests inspect.
#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <utility>
#include <vector>

#include "input/params.h"
#include "input/settings.h"
#include "render/frame_renderer.h"

namespace pv {

// A parsed command line: the subcommand, its settings, and the input and output it names.
struct Command : Settings {
    enum Kind { None, Generate, Extract, Render, Convert, Info, View } kind = None;
    std::string output;  // -o
};

class CommandLine {
public:
    CommandLine();
    // Throws CLI::ParseError (including CLI::CallForHelp) on bad or help requests.
    Command parse(int argc, const char* const* argv);
    // Prints CLI11's message for a parse error and returns the exit code.
    int exit(const CLI::Error& e) { return app_.exit(e); }

private:
    struct Subcommand {
        CLI::App* app = nullptr;
        Command::Kind kind = Command::None;
        std::vector<std::pair<CLI::Option*, const Param*>> options;  // what the table gave it
    };
    Subcommand& add(const char* name, const char* description, Command::Kind kind, unsigned command);

    CLI::App app_;
    Command cmd_;  // the input and -o bind here; everything else comes from the table
    std::vector<Subcommand> subs_;
};

// Runs a parsed command; returns the process exit code. Throws pv::Error on failure.
int runCommand(const Command& cmd);

// The renderer a render or view command opens: its settings' renderer, with progress, verbose lines and notes on
// the terminal as -q and -v ask.
RendererOptions terminalRendererOptions(const Command& c);
// `pvcast view` (cli/view_command.cpp); one line saying so when pvcast was built without the viewer.
int runView(const Command& c);
// The `pvcast render` command line that renders frame `o` of c's input (with `input`'s live parameters where
// given), on c's backend, into `output`.
std::string renderCommandLine(const Command& c, const RenderOptions& o, const std::string& output,
                              const InputOptions* input = nullptr);
// Frame `current` with render flags applied (the viewer's `set --min-swirl 0.5`); throws pv::Error. With `input`,
// the viewer's live input parameters (`set --observer-radius 3`) are applied to it too.
RenderOptions applyRenderFlags(const Command& c, const RenderOptions& current, const std::vector<std::string>& flags,
                               InputOptions* input = nullptr);

}  // namespace pv
