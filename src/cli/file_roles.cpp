// Which files a command reads and writes, by option, into the library's role table; the formats its outputs name.
#include "cli/file_roles.h"

#include <string>

#include "core/output_formats.h"
#include "input/input.h"

namespace pv {

namespace {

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

FileRoles fileRoles(const Command& c) {
    FileRoles roles;
    addInputRoles(roles, c.in, c.timeSeries);
    roles.input("the camera file", c.cameraFile);
    roles.input("the script", c.script);
    roles.output("-o", c.output);
    roles.output("--export-nanovdb", c.exportNanoVdb);
    roles.output("--stats-json", c.statsJson);
    roles.output("--frame-log", c.frameLog);
    roles.output("--screenshot", c.screenshot);
    return roles;
}

void checkOutputNames(const Command& c) {
    const std::string name = commandName(c.kind);
    if (name.empty()) return;
    if (!c.output.empty()) outputFormat(name, c.output);
    if (!c.screenshot.empty()) outputFormat(name, c.screenshot, "--screenshot");
}

}  // namespace pv
