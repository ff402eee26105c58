// The role table of a command: the files it reads and writes, checked before any work (core/file_roles.h), and the
// output policy's check of the formats its outputs name (core/output_formats.h).
#pragma once
#include "cli/command_line.h"
#include "core/file_roles.h"

namespace pv {

// The table of c's files: its inputs (the field, its w file or a time series' frames and list, --camera,
// --script) and its outputs (-o, --export-nanovdb, --stats-json, --frame-log, --screenshot). Throws pv::Error
// naming both roles when an output is one of the inputs or another output.
FileRoles fileRoles(const Command& c);

// Throws pv::Error when -o (or view's --screenshot) has an extension the subcommand does not write
// (core/output_formats.h): render -o x.jpg, extract -o x.obj.
void checkOutputNames(const Command& c);

// Both, as main() runs them before any work.
inline void checkFileRoles(const Command& c) {
    (void)fileRoles(c);
    checkOutputNames(c);
}

}  // namespace pv
