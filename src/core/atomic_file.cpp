// AtomicFile: exclusive temp-file creation, checked flush/fsync/close, and rename onto the target.
#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>

#include "core/error.h"

namespace pv {

namespace {

std::string cannotWrite(const std::string& path, int err) {
    return "cannot write '" + path + "': " + std::strerror(err);
}

// Random suffix so concurrent writers (threads or processes) never share a temp name.
std::string randomSuffix() {
    thread_local std::mt19937_64 rng{(std::uint64_t(std::random_device{}()) << 32) ^ std::random_device{}()};
    static const char hex[] = "0123456789abcdef";
    std::uint64_t r = rng();
    std::string s(12, '0');
    for (char& c : s) {
        c = hex[r & 15];
        r >>= 4;
    }
    return s;
}

}  // namespace

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
    const std::string prefix = path + ".tmp-" + std::to_string(::getpid()) + "-";
    int fd = -1;
    // O_EXCL makes a name collision fail instead of clobbering another writer's temp file; retry a few names.
    for (int attempt = 0; attempt < 16 && fd < 0; ++attempt) {
        temp_ = prefix + randomSuffix();
        fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0 && errno != EEXIST) throw Error(cannotWrite(path_, errno));
    }
    if (fd < 0) throw Error(cannotWrite(path_, EEXIST));
    file_ = ::fdopen(fd, "wb");
    if (!file_) {
        int err = errno;
        ::close(fd);
        ::unlink(temp_.c_str());
        throw Error(cannotWrite(path_, err));
    }
}

AtomicFile::~AtomicFile() {
    if (file_) std::fclose(file_);
    if (!committed_) ::unlink(temp_.c_str());
}

void AtomicFile::fail(int err) {
    if (file_) std::fclose(file_);
    file_ = nullptr;
    ::unlink(temp_.c_str());
    throw Error(cannotWrite(path_, err ? err : EIO));
}

void AtomicFile::write(const void* data, std::size_t size) {
    if (!file_) throw Error("cannot write '" + path_ + "': file already committed or failed");
    if (size == 0) return;
    errno = 0;
    if (std::fwrite(data, 1, size, file_) != size) fail(errno);
}

void AtomicFile::commit() {
    if (!file_) throw Error("cannot write '" + path_ + "': file already committed or failed");
    // Check each stage: a full disk may surface at fwrite, fflush, fsync (NFS, quotas) or even fclose.
    errno = 0;
    if (std::fflush(file_) != 0 || std::ferror(file_)) fail(errno);
    if (::fsync(::fileno(file_)) != 0 && errno != EINVAL) fail(errno);
    std::FILE* f = file_;
    file_ = nullptr;
    if (std::fclose(f) != 0) fail(errno);
    if (std::rename(temp_.c_str(), path_.c_str()) != 0) fail(errno);
    committed_ = true;
}

void writeFileAtomically(const std::string& path, const std::string& bytes) {
    AtomicFile f(path);
    f.write(bytes.data(), bytes.size());
    f.commit();
}

}  // namespace pv
