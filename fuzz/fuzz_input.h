// What every fuzz target shares: the input's bytes as a real regular file (a memfd) for the path-based openers.
#pragma once
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

namespace pvfuzz {

// The bytes as an anonymous regular file, named /proc/self/fd/N: the openers take it like any other path. One
// memfd serves every run, rewritten in place, so its pages are not allocated afresh for each input.
class MemFile {
public:
    MemFile(const std::uint8_t* data, std::size_t size) {
        static const int fd = ::memfd_create("pvcast-fuzz", MFD_CLOEXEC);
        for (std::size_t done = 0; fd >= 0 && done < size;) {
            const ssize_t n = ::pwrite(fd, data + done, size - done, off_t(done));
            if (n <= 0) break;
            done += std::size_t(n);
        }
        if (fd >= 0 && ::ftruncate(fd, off_t(size)) != 0) path_ = "/nonexistent";
        if (path_.empty()) path_ = "/proc/self/fd/" + std::to_string(fd);
    }
    const std::string& path() const { return path_; }

private:
    std::string path_;
};

}  // namespace pvfuzz
