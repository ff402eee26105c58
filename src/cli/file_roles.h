// Refuses a command whose outputs would overwrite its inputs or each other, or name a format it does not write,
// before any work is done.
#pragma once
#include "cli/command_line.h"

namespace pv {

// Throws pv::Error naming both roles when -o, --export-nanovdb or --stats-json is the same file as an input (the
// field, its w file or a time-series frame; by device and inode, so symlinks and hard links count) or as another
// output. Outputs that do not exist yet are compared by their resolved paths. Inputs a reader finds only inside a
// file (a NRRD header's data file) are guarded later: AtomicFile never publishes over a file open for reading.
// Then refuses, with checkOutputNames, an output whose extension the command does not write.
void checkFileRoles(const Command& c);

// Throws pv::Error when -o (or view's --screenshot) has an extension the subcommand does not write
// (core/output_formats.h): render -o x.jpg, extract -o x.obj.
void checkOutputNames(const Command& c);

}  // namespace pv
