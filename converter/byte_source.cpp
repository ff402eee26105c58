// File-range and in-memory byte sources: bounds are checked here so no reader indexes past its data.
#include "converter/byte_source.h"

#include <cstring>

#include "core/error.h"

namespace pv {

FileRangeSource::FileRangeSource(SharedFile file, std::uint64_t start, std::uint64_t length)
    : file_(std::move(file)), start_(start), length_(length) {}

void FileRangeSource::read(std::uint64_t offset, std::size_t n, unsigned char* out) {
    if (offset > length_ || n > length_ - offset)
        throw Error("'" + file_->path() + "': read past the end of the data (" + std::to_string(offset + n) + " > " +
                    std::to_string(length_) + " bytes)");
    file_->readAt(start_ + offset, out, n);
}

MemorySource::MemorySource(std::vector<unsigned char> bytes, std::string what)
    : bytes_(std::move(bytes)), what_(std::move(what)) {}

void MemorySource::read(std::uint64_t offset, std::size_t n, unsigned char* out) {
    if (offset > bytes_.size() || n > bytes_.size() - offset)
        throw Error(what_ + ": read past the end of the data (" + std::to_string(offset + n) + " > " +
                    std::to_string(bytes_.size()) + " bytes)");
    if (n) std::memcpy(out, bytes_.data() + offset, n);
}

void FileStream::pull(void* out, std::size_t n) {
    file_->readAt(pos_, out, n);
    pos_ += n;
}

}  // namespace pv
