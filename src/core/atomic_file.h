// Write-then-rename output files, so a crash or a full disk never leaves a half-written result behind.
#pragma once
#include <cstddef>
#include <cstdio>
#include <string>

namespace pv {

// Writes go to "<path>.tmp-<pid>-<random>" in the target's directory (same filesystem, so the final
// rename is atomic); commit() checks every stage for errors and renames onto the target. Without a
// successful commit() the destructor deletes the temporary file and the target is left untouched.
class AtomicFile {
public:
    // Throws pv::Error("cannot write '<path>': <reason>") when the temporary file cannot be created.
    explicit AtomicFile(const std::string& path);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    // The open temporary stream, for C libraries (libpng) that write through a FILE*; errors it hits
    // are caught by commit() through ferror().
    std::FILE* file() { return file_; }
    // Throws pv::Error on a short write (e.g. ENOSPC).
    void write(const void* data, std::size_t size);
    // Flushes, fsyncs, closes and renames; throws pv::Error if any step fails (the temp file is removed).
    void commit();

    const std::string& path() const { return path_; }
    const std::string& tempPath() const { return temp_; }

private:
    [[noreturn]] void fail(int err);

    std::string path_;
    std::string temp_;
    std::FILE* file_ = nullptr;
    bool committed_ = false;
};

// Replaces `path` with `bytes` atomically; throws pv::Error on any failure.
void writeFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace pv
