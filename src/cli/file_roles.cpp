// Which files a command reads and writes, and the pairwise checks between them.
#include "cli/file_roles.h"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "converter/volume_reader.h"
#include "core/error.h"
#include "core/files.h"
#include "core/generators.h"
#include "core/output_formats.h"

namespace pv {

namespace {

namespace fs = std::filesystem;

using Role = std::pair<std::string, std::string>;  // what it is ("-o", "the input"), the path

// Same file when both exist (device and inode); otherwise the same path once symlinks are resolved.
bool samePath(const std::string& a, const std::string& b) {
    if (fileIdOf(a) && fileIdOf(b)) return sameFile(a, b);
    std::error_code ea, eb;
    const fs::path ca = fs::weakly_canonical(a, ea), cb = fs::weakly_canonical(b, eb);
    return !ea && !eb && ca == cb;
}

std::vector<Role> inputsOf(const Command& c) {
    std::vector<Role> in;
    if (c.in.input.empty() || findGenerator(c.in.input)) return in;
    if (c.timeSeries) {
        try {
            for (const std::string& f : expandFrameList(c.in.input)) in.push_back({"the input frame", f});
        } catch (const Error&) {
            // The run itself reports a list that does not expand, with its own message.
        }
        if (c.in.input[0] == '@') in.push_back({"the frame list", c.in.input.substr(1)});
    } else {
        in.push_back({"the input", c.in.input});
    }
    if (c.in.w != "a" && c.in.w != "b" && !c.in.w.empty()) in.push_back({"the w file", c.in.w});
    return in;
}

// The subcommand's name as the output policy (core/output_formats.h) knows it; "" for one that writes no -o.
const char* commandName(Command::Kind k) {
    switch (k) {
        case Command::Generate: return "generate";
        case Command::Extract: return "extract";
        case Command::Render: return "render";
        case Command::Convert: return "convert";
        case Command::View: return "view";
        default: return "";
    }
}

}  // namespace

void checkOutputNames(const Command& c) {
    const std::string name = commandName(c.kind);
    if (name.empty()) return;
    if (!c.output.empty()) outputFormat(name, c.output);
    if (!c.screenshot.empty()) outputFormat(name, c.screenshot, "--screenshot");
}

void checkFileRoles(const Command& c) {
    std::vector<Role> out;
    if (!c.output.empty()) out.push_back({"-o", c.output});
    if (!c.exportNanoVdb.empty()) out.push_back({"--export-nanovdb", c.exportNanoVdb});
    if (!c.statsJson.empty()) out.push_back({"--stats-json", c.statsJson});
    for (const Role& i : inputsOf(c))
        for (const Role& o : out)
            if (fileIdOf(i.second) && sameFile(i.second, o.second))
                throw Error(o.first + " '" + o.second + "' is " + i.first + " '" + i.second +
                            "'; refusing to overwrite an input");
    for (std::size_t a = 0; a < out.size(); ++a)
        for (std::size_t b = a + 1; b < out.size(); ++b)
            if (samePath(out[a].second, out[b].second))
                throw Error(out[a].first + " '" + out[a].second + "' and " + out[b].first + " '" + out[b].second +
                            "' name the same file; each output needs its own");
    checkOutputNames(c);
}

}  // namespace pv
