// AtomicFile: target checks, exclusive temp-file creation, checked flush/fsync/close, rename and directory fsync.
#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <random>

#include "core/cleanup.h"
#include "core/error.h"
#include "core/files.h"

namespace pv {

namespace {

std::string cannotWrite(const std::string& path, const std::string& why) { return "cannot write '" + path + "': " + why; }
std::string cannotWrite(const std::string& path, int err) { return cannotWrite(path, std::strerror(err)); }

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

const char* const kInputClash = "it is an input of this command; refusing to overwrite it";

std::string directoryOf(const std::string& path) {
    const std::size_t slash = path.find_last_of('/');
    if (slash == std::string::npos) return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

// A rename is durable only once the directory entry is on disk too. Filesystems that cannot fsync a directory
// (EINVAL, e.g. some FUSE mounts) have nothing more to offer, so that is not an error.
int syncDirectory(const std::string& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return errno;
    int err = 0;
    if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) err = errno;
    ::close(fd);
    return err;
}

}  // namespace

AtomicFile::AtomicFile(const std::string& path) : path_(path), target_(path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0) {
        if (isOpenInput(FileId{st.st_dev, st.st_ino})) throw Error(cannotWrite(path_, kInputClash));
        if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
            // Opened on the first write: a FIFO's open blocks until a reader comes, and a probe writes nothing.
            if (::access(path.c_str(), W_OK) != 0) throw Error(cannotWrite(path_, errno));
            direct_ = true;
            temp_ = path;
            return;
        }
        if (!S_ISREG(st.st_mode))
            throw Error(cannotWrite(path_, "it is " + fileKindText(st.st_mode) +
                                               "; outputs are regular files, character devices or FIFOs"));
        if (char* real = ::realpath(path.c_str(), nullptr)) {
            target_ = real;
            std::free(real);
        }
    }
    const std::string prefix = target_ + ".tmp-" + std::to_string(::getpid()) + "-";
    int fd = -1;
    // O_EXCL makes a name collision fail instead of clobbering another writer's temp file; retry a few names.
    for (int attempt = 0; attempt < 16 && fd < 0; ++attempt) {
        temp_ = prefix + randomSuffix();
        slot_ = registerTempPath(temp_);  // before the file exists, so no signal can slip in between
        fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0) {
            const int err = errno;
            unregisterTempPath(slot_);
            slot_ = -1;
            if (err != EEXIST) throw Error(cannotWrite(path_, err));
        }
    }
    if (fd < 0) throw Error(cannotWrite(path_, EEXIST));
    file_ = ::fdopen(fd, "wb");
    if (!file_) {
        int err = errno;
        ::close(fd);
        ::unlink(temp_.c_str());
        unregisterTempPath(slot_);
        throw Error(cannotWrite(path_, err));
    }
}

AtomicFile::~AtomicFile() {
    if (file_) std::fclose(file_);
    if (!direct_ && !committed_) ::unlink(temp_.c_str());
    unregisterTempPath(slot_);
}

void AtomicFile::openDirect() {
    const int fd = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) throw Error(cannotWrite(path_, errno));
    file_ = ::fdopen(fd, "wb");
    if (!file_) {
        const int err = errno;
        ::close(fd);
        throw Error(cannotWrite(path_, err));
    }
}

std::FILE* AtomicFile::file() {
    if (direct_ && !file_ && !committed_) openDirect();
    return file_;
}

void AtomicFile::fail(int err) {
    if (file_) std::fclose(file_);
    file_ = nullptr;
    if (!direct_) ::unlink(temp_.c_str());
    throw Error(cannotWrite(path_, err ? err : EIO));
}

void AtomicFile::write(const void* data, std::size_t size) {
    if (!file()) throw Error(cannotWrite(path_, "file already committed or failed"));
    if (size == 0) return;
    errno = 0;
    if (std::fwrite(data, 1, size, file_) != size) fail(errno);
}

void AtomicFile::commit() {
    if (committed_ || (!file_ && !direct_)) throw Error(cannotWrite(path_, "file already committed or failed"));
    // Check each stage: a full disk may surface at fwrite, fflush, fsync (NFS, quotas) or even fclose.
    errno = 0;
    if (file_ && (std::fflush(file_) != 0 || std::ferror(file_))) fail(errno);
    if (direct_) {
        std::FILE* f = file_;
        file_ = nullptr;
        committed_ = true;
        if (f && std::fclose(f) != 0) throw Error(cannotWrite(path_, errno));
        return;
    }
    if (::fsync(::fileno(file_)) != 0 && errno != EINVAL) fail(errno);
    std::FILE* f = file_;
    file_ = nullptr;
    if (std::fclose(f) != 0) fail(errno);
    // The inputs are open by now (the probe at construction ran before they were): never replace one of them.
    if (auto id = fileIdOf(target_); id && isOpenInput(*id)) {
        ::unlink(temp_.c_str());
        throw Error(cannotWrite(path_, kInputClash));
    }
    if (std::rename(temp_.c_str(), target_.c_str()) != 0) fail(errno);
    committed_ = true;
    unregisterTempPath(slot_);
    slot_ = -1;
    if (int err = syncDirectory(directoryOf(target_))) throw Error(cannotWrite(path_, err));
}

void writeFileAtomically(const std::string& path, const std::string& bytes) {
    AtomicFile f(path);
    f.write(bytes.data(), bytes.size());
    f.commit();
}

}  // namespace pv
