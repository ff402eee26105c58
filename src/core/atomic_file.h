// Write-then-rename output files, so a crash, a full disk or a kill never leaves a half-written result behind.
#pragma once
#include <cstddef>
#include <cstdio>
#include <string>

namespace pv {

// A regular (or new) target is written to "<target>.tmp-<pid>-<random>" in its directory (same filesystem, so the
// final rename is atomic); commit() checks every stage for errors, fsyncs the file, renames it onto the target and
// fsyncs the directory, so the result survives a power cut once commit() returns. Without a successful commit()
// the destructor deletes the temporary file, and so does a fatal signal (core/cleanup.h): the target is left
// untouched. A symlinked target is written through: the link stays, the file it names is replaced.
//
// A character device or a FIFO (-o /dev/stdout, -o /dev/null, a named pipe) is written directly, opened on the first
// write: renaming over it would replace the device with a regular file. Such writes are not atomic; whatever reads
// the pipe sees the bytes as they come. Directories, block devices and sockets are refused, and so is a target
// this process has open as an input (core/files.h), checked when the file is created and again before the rename.
class AtomicFile {
public:
    // Throws pv::Error("cannot write '<path>': <reason>") when the target is refused or the temporary file cannot
    // be created.
    explicit AtomicFile(const std::string& path);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    // The open stream, for C libraries (libpng) that write through a FILE*; errors it hits are caught by commit()
    // through ferror().
    std::FILE* file();
    // Throws pv::Error on a short write (e.g. ENOSPC).
    void write(const void* data, std::size_t size);
    // Flushes, fsyncs, closes and renames; throws pv::Error if any step fails (the temp file is removed).
    void commit();

    const std::string& path() const { return path_; }
    // Where the bytes go before commit(): the temporary file, or the target itself when written directly.
    const std::string& tempPath() const { return temp_; }
    // True for a character device or FIFO target, written in place.
    bool direct() const { return direct_; }

private:
    [[noreturn]] void fail(int err);
    void openDirect();

    std::string path_;    // as the user named it, for messages
    std::string target_;  // what the rename replaces: path_ with symlinks resolved
    std::string temp_;
    std::FILE* file_ = nullptr;
    int slot_ = -1;       // cleanup registration of temp_
    bool direct_ = false;
    bool committed_ = false;
};

// Replaces `path` with `bytes` atomically; throws pv::Error on any failure.
void writeFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace pv
