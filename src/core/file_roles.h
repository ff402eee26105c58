// The file-role table: which files one command (or one front-end call) reads and writes, so that no output ever
// lands on an input or on another output, whichever front end names them.
//
// Files are compared by identity (device and inode, so symlinks and hard links count) when both exist, else by
// their paths with symlinks resolved. AtomicFile adds the runtime guard beside it: it never publishes over a file
// this process has open for reading (core/files.h), which covers inputs a reader finds only inside a file (a NRRD
// header's data file). The table covers the inputs that are read and closed before anything is written (camera
// files, scripts) and the outputs named later (a viewer script's screenshots).
#pragma once
#include <string>
#include <vector>

namespace pv {

class FileRoles {
public:
    // A file the command reads: `role` names it in messages ("the input", "the camera file", "the script").
    // Empty paths are ignored, and so is a file named again in the same role.
    void input(const std::string& role, const std::string& path);
    // A file the command writes for its whole run ("-o", "--frame-log"): throws pv::Error when it is one of the
    // inputs or one of the outputs named before it. Empty paths are ignored.
    void output(const std::string& role, const std::string& path);
    // A file written on the way (a script's `screenshot F`): throws as output() does, but is not remembered, so
    // two steps may write the same file in turn.
    void checkWrite(const std::string& role, const std::string& path) const;

    struct Entry {
        std::string role, path;
    };

private:
    std::vector<Entry> inputs_, outputs_;
};

// Whether two paths name the same file: by identity when both exist, else by their resolved paths.
bool samePath(const std::string& a, const std::string& b);

}  // namespace pv
