// Spells the `pvcast render` command line that renders a given frame of a command's input: what the viewer prints.
#include <sstream>

#include "cli/command_line.h"
#include "input/params.h"

namespace pv {

namespace {

// POSIX shell quoting: bare when only safe characters, else single quotes.
std::string quote(const std::string& s) {
    if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./,:@%") ==
                          std::string::npos)
        return s;
    std::string q = "'";
    for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    return q + "'";
}

}  // namespace

std::string renderCommandLine(const Command& c, const RenderOptions& o, const std::string& output,
                              const InputOptions* input) {
    Settings s = c;
    s.render = o;
    if (input) s.in = *input;
    s.cameraFile.clear();  // the frame's camera is spelled out: it is the file's, or where the user moved it
    std::ostringstream line;
    line << "pvcast render " << quote(s.in.input);
    for (const std::string& word : changedFlagWords(s, kCmdRender)) line << " " << quote(word);
    line << " -o " << quote(output);
    return line.str();
}

RenderOptions applyRenderFlags(const Command& c, const RenderOptions& current, const std::vector<std::string>& flags,
                               InputOptions* input) {
    Settings s = c;
    s.render = current;
    if (input) s.in = *input;
    s.cameraFile.clear();  // a camera file given at start is already in `current`; only a new --camera reads one
    applyFlagWords(s, flags, kCmdView);
    if (input) *input = s.in;
    return frameOptions(s);
}

}  // namespace pv
