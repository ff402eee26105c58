// What a path names before pvcast touches it: regular-file opens that never block, file identity, open inputs.
//
// Inputs must be regular files: a FIFO would block the open (and could be read only once, while the converter reads
// its input twice), a directory or a device is no data set. Outputs must never land on an input: every file opened
// through openInputFile is remembered (by device and inode, so symlinks and hard links count) until it is closed,
// and AtomicFile refuses to publish over one.
#pragma once
#include <sys/types.h>

#include <optional>
#include <string>

namespace pv {

// "a directory", "a FIFO", "a character device", ... for messages; "a regular file" for S_IFREG.
std::string fileKindText(mode_t mode);

// Opens `path` read-only without ever blocking (stat first, then O_NONBLOCK, then fstat again, since the path may
// change in between) and registers it as an open input. Throws pv::Error("cannot open '<path>': ...") for a missing
// file, one that is not regular ("it is a FIFO, not a regular file") or any other failure; with `what` ("camera
// file"), "cannot read camera file '<path>': ...".
int openInputFile(const std::string& path, const std::string& what = "");
// Unregisters and closes a descriptor from openInputFile.
void closeInputFile(int fd);

// Owns a descriptor from openInputFile (closed by closeInputFile), so a constructor that throws after opening
// leaks neither the descriptor nor its entry in the open-input table.
class InputFd {
public:
    explicit InputFd(const std::string& path, const std::string& what = "") : fd_(openInputFile(path, what)) {}
    ~InputFd() { closeInputFile(fd_); }
    InputFd(const InputFd&) = delete;
    InputFd& operator=(const InputFd&) = delete;
    int get() const { return fd_; }

private:
    int fd_;
};

// The whole text of a small input file (a camera file, a viewer script) under the input policy: opened by
// openInputFile, so FIFOs, directories and devices are refused at once, and refused when it holds more than
// `maxBytes`, a cap from what the format can need, before anything that size is allocated (a file that grows
// while it is read is caught too). Throws pv::Error naming `what` and the path.
std::string readInputFile(const std::string& path, std::size_t maxBytes, const std::string& what);

// Identity of a file (device and inode), following symlinks; nullopt when the path does not exist.
struct FileId {
    dev_t dev = 0;
    ino_t ino = 0;
    bool operator==(const FileId& o) const { return dev == o.dev && ino == o.ino; }
};
std::optional<FileId> fileIdOf(const std::string& path);
// True when both paths exist and name the same file (also through symlinks and hard links).
bool sameFile(const std::string& a, const std::string& b);
// True when this process has the file open through openInputFile.
bool isOpenInput(const FileId& id);

// The memory this machine can give a new allocation: MemAvailable from /proc/meminfo, capped by the cgroup's
// memory.max when there is one; the physical memory when /proc is not readable.
std::size_t availableMemoryBytes();

}  // namespace pv
