// Which files a command reads and writes, by option, into the library's role table.
#include "cli/file_roles.h"

#include "input/input.h"

namespace pv {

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

}  // namespace pv
