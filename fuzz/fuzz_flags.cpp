// libFuzzer target for the render/convert flag parser (pv::CommandLine::parse, CLI11 underneath) and the viewer's
// `set` (render flags applied onto a frame). The input is argv: words separated by NUL bytes, after "pvcast"; a
// first byte of 0 sends the words to `set` instead. CLI11's ParseError and pv::Error are clean refusals; a crash, a
// sanitizer report or another exception is a finding. A parsed command's role table and render command line are
// built too, as main() and the viewer build them (no file is opened: the camera file is not read).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "cli/command_line.h"
#include "cli/file_roles.h"
#include "core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const bool set = size > 0 && data[0] == 0;
    std::vector<std::string> words;
    std::string word;
    for (std::size_t i = set ? 1 : 0; i < size; ++i) {
        if (data[i] == 0) words.push_back(word), word.clear();
        else word += char(data[i]);
    }
    words.push_back(word);
    if (words.size() > 64) return 0;  // CLI11 is quadratic in the argument count, and argv is never that long
    try {
        pv::CommandLine cli;
        if (set) {
            pv::Command base = cli.parse(3, std::vector<const char*>{"pvcast", "view", "stuart"}.data());
            const pv::RenderOptions frame = pv::applyRenderFlags(base, base.render, words);
            (void)pv::renderCommandLine(base, frame, "x.png");
            return 0;
        }
        std::vector<const char*> argv{"pvcast"};
        for (const std::string& w : words) argv.push_back(w.c_str());
        const pv::Command c = cli.parse(int(argv.size()), argv.data());
        (void)pv::fileRoles(c);
        if (c.kind == pv::Command::Render || c.kind == pv::Command::View) {
            (void)pv::rendererOptions(c);
            (void)pv::renderCommandLine(c, c.render, "x.png");
        }
    } catch (const CLI::ParseError&) {
    } catch (const pv::Error&) {
    }
    return 0;
}
