// pread-based input: no shared file position, so seeking readers never disturb each other.
#include "converter/input_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "core/error.h"
#include "core/files.h"

namespace pv {

InputFile::InputFile(const std::string& path) : path_(path), fd_(path) {
    struct stat st {};
    if (::fstat(fd_.get(), &st) != 0) throw Error("cannot open '" + path + "': " + std::strerror(errno));
    size_ = std::uint64_t(st.st_size);
}

InputFile::~InputFile() = default;

std::size_t InputFile::readSome(std::uint64_t offset, void* out, std::size_t n) const {
    std::size_t done = 0;
    auto* bytes = static_cast<unsigned char*>(out);
    while (done < n) {
        // Linux caps one read at about 2 GiB; asking for less keeps every call well inside that.
        const std::size_t ask = std::min<std::size_t>(n - done, std::size_t(1) << 30);
        const ssize_t got = ::pread(fd_.get(), bytes + done, ask, off_t(offset + done));
        if (got < 0) {
            if (errno == EINTR) continue;
            throw Error("cannot read '" + path_ + "': " + std::strerror(errno));
        }
        if (got == 0) break;
        done += std::size_t(got);
    }
    return done;
}

void InputFile::readAt(std::uint64_t offset, void* out, std::size_t n) const {
    if (readSome(offset, out, n) != n)
        throw Error("cannot read '" + path_ + "': unexpected end of file (wanted " + std::to_string(n) +
                    " bytes at offset " + std::to_string(offset) + ")");
}

}  // namespace pv
