// A read-only input file read at explicit offsets (pread), so one descriptor serves any number of readers.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "core/files.h"

namespace pv {

class InputFile {
public:
    // Throws pv::Error("cannot open '<path>': <reason>"); directories, FIFOs and devices are refused without blocking
    // (core/files.h), and the file counts as an open input (no output may replace it) while this object lives.
    explicit InputFile(const std::string& path);
    ~InputFile();
    InputFile(const InputFile&) = delete;
    InputFile& operator=(const InputFile&) = delete;

    const std::string& path() const { return path_; }
    std::uint64_t size() const { return size_; }

    // Exactly n bytes at offset; throws pv::Error on an I/O error or when the file ends first
    // (it may have shrunk since it was opened).
    void readAt(std::uint64_t offset, void* out, std::size_t n) const;
    // Up to n bytes at offset; fewer only at the end of the file.
    std::size_t readSome(std::uint64_t offset, void* out, std::size_t n) const;

private:
    std::string path_;
    InputFd fd_;
    std::uint64_t size_ = 0;
};

using SharedFile = std::shared_ptr<const InputFile>;
inline SharedFile openShared(const std::string& path) { return std::make_shared<const InputFile>(path); }

}  // namespace pv
