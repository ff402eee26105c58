// Non-blocking regular-file opens, the open-input table, file identity and the machine's available memory.
#include "core/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <string>

#include "core/error.h"

namespace pv {

namespace {

std::mutex inputsMutex;
std::map<std::pair<dev_t, ino_t>, int>& openInputs() {
    static std::map<std::pair<dev_t, ino_t>, int> m;  // identity -> open count
    return m;
}
std::map<int, std::pair<dev_t, ino_t>>& inputFds() {
    static std::map<int, std::pair<dev_t, ino_t>> m;
    return m;
}

[[noreturn]] void cannotOpen(const std::string& path, const std::string& what, const std::string& why) {
    throw Error((what.empty() ? "cannot open '" : "cannot read " + what + " '") + path + "': " + why);
}

std::string sizeText(std::uint64_t bytes) {
    if (bytes >= (std::uint64_t(1) << 20) && bytes % (std::uint64_t(1) << 20) == 0)
        return std::to_string(bytes >> 20) + " MiB";
    return std::to_string(bytes) + " bytes";
}

std::string notRegular(mode_t mode) { return "it is " + fileKindText(mode) + ", not a regular file"; }

}  // namespace

std::string fileKindText(mode_t mode) {
    if (S_ISREG(mode)) return "a regular file";
    if (S_ISDIR(mode)) return "a directory";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a file";
}

int openInputFile(const std::string& path, const std::string& what) {
    struct stat st {};
    // stat first: opening a device can have side effects (a tape rewinds), so non-regular files are never opened.
    if (::stat(path.c_str(), &st) != 0) cannotOpen(path, what, std::strerror(errno));
    if (!S_ISREG(st.st_mode)) cannotOpen(path, what, notRegular(st.st_mode));
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
    if (fd < 0) cannotOpen(path, what, std::strerror(errno));
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        const int err = errno;
        ::close(fd);
        cannotOpen(path, what, S_ISREG(st.st_mode) ? std::strerror(err) : notRegular(st.st_mode));
    }
    // Regular files ignore O_NONBLOCK, but clear it anyway so the descriptor behaves like any other.
    const int flags = ::fcntl(fd, F_GETFL);
    if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    std::lock_guard<std::mutex> lock(inputsMutex);
    ++openInputs()[{st.st_dev, st.st_ino}];
    inputFds()[fd] = {st.st_dev, st.st_ino};
    return fd;
}

void closeInputFile(int fd) {
    if (fd < 0) return;
    {
        std::lock_guard<std::mutex> lock(inputsMutex);
        auto it = inputFds().find(fd);
        if (it != inputFds().end()) {
            auto c = openInputs().find(it->second);
            if (c != openInputs().end() && --c->second == 0) openInputs().erase(c);
            inputFds().erase(it);
        }
    }
    ::close(fd);
}

std::string readInputFile(const std::string& path, std::size_t maxBytes, const std::string& what) {
    InputFd fd(path, what);
    struct stat st {};
    const std::string tooLarge =
        what + " '" + path + "' is larger than " + sizeText(maxBytes) + ", more than a " + what + " can need; refusing";
    if (::fstat(fd.get(), &st) == 0 && std::uint64_t(st.st_size) > maxBytes) throw Error(tooLarge);
    std::string text(std::size_t(st.st_size), '\0');
    std::size_t got = 0;
    // One byte past the size read so far tells a file that grew since the fstat.
    for (;;) {
        if (got == text.size()) {
            if (text.size() > maxBytes) throw Error(tooLarge);
            text.resize(std::min(maxBytes + 1, std::max<std::size_t>(text.size() * 2, 4096)));
        }
        const ssize_t n = ::read(fd.get(), &text[got], text.size() - got);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) throw Error("cannot read " + what + " '" + path + "': " + std::strerror(errno));
        if (n == 0) break;
        got += std::size_t(n);
    }
    if (got > maxBytes) throw Error(tooLarge);
    text.resize(got);
    return text;
}

std::optional<FileId> fileIdOf(const std::string& path) {
    struct stat st {};
    if (path.empty() || ::stat(path.c_str(), &st) != 0) return std::nullopt;
    return FileId{st.st_dev, st.st_ino};
}

bool sameFile(const std::string& a, const std::string& b) {
    const auto x = fileIdOf(a), y = fileIdOf(b);
    return x && y && *x == *y;
}

bool isOpenInput(const FileId& id) {
    std::lock_guard<std::mutex> lock(inputsMutex);
    return openInputs().count({id.dev, id.ino}) > 0;
}

std::size_t availableMemoryBytes() {
    std::size_t avail = 0;
    {
        std::ifstream meminfo("/proc/meminfo");
        std::string key;
        unsigned long long kb = 0;
        while (meminfo >> key >> kb) {
            if (key == "MemAvailable:") {
                avail = std::size_t(kb) * 1024;
                break;
            }
            meminfo.ignore(256, '\n');
        }
    }
    if (avail == 0) {
        const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
        avail = pages > 0 && page > 0 ? std::size_t(pages) * std::size_t(page) : std::size_t(1) << 32;
    }
    // A container's limit (cgroup v2) is what the kernel enforces, whatever the host has free ("max": no limit).
    std::ifstream max("/sys/fs/cgroup/memory.max"), current("/sys/fs/cgroup/memory.current");
    unsigned long long limit = 0, used = 0;
    if (max >> limit && current >> used && used < limit && limit - used < avail) avail = std::size_t(limit - used);
    return avail;
}

}  // namespace pv
