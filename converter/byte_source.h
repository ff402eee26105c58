// Where an array's bytes come from, uncompressed: random access (ByteSource) or sequential pulls (ByteStream).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "converter/input_file.h"

namespace pv {

// The uncompressed bytes of one stored array, read at any offset. Sequential decoders implement
// backward reads by restarting, so callers should read in increasing order where they can.
class ByteSource {
public:
    virtual ~ByteSource() = default;
    // Exactly n bytes at offset; throws pv::Error when they are not there (truncated or corrupt input).
    virtual void read(std::uint64_t offset, std::size_t n, unsigned char* out) = 0;
    // How many bytes the source holds (or claims to: compressed sources know only their header's word).
    virtual std::uint64_t size() const = 0;
};

// A byte range of a file, read with pread: the zero-copy path for uncompressed data.
class FileRangeSource : public ByteSource {
public:
    FileRangeSource(SharedFile file, std::uint64_t start, std::uint64_t length);
    void read(std::uint64_t offset, std::size_t n, unsigned char* out) override;
    std::uint64_t size() const override { return length_; }

private:
    SharedFile file_;
    std::uint64_t start_, length_;
};

// Bytes already decoded into memory (base64 payloads).
class MemorySource : public ByteSource {
public:
    MemorySource(std::vector<unsigned char> bytes, std::string what);
    void read(std::uint64_t offset, std::size_t n, unsigned char* out) override;
    std::uint64_t size() const override { return bytes_.size(); }

private:
    std::vector<unsigned char> bytes_;
    std::string what_;
};

// Bytes pulled in order, for headers whose length is only known once their first words are read.
class ByteStream {
public:
    virtual ~ByteStream() = default;
    // Exactly n bytes; throws pv::Error when the stream ends first.
    virtual void pull(void* out, std::size_t n) = 0;
    // An upper bound on the bytes still available, to refuse a lying header before allocating for it.
    virtual std::uint64_t remainingBound() const = 0;
};

// Sequential reads from a file offset.
class FileStream : public ByteStream {
public:
    FileStream(SharedFile file, std::uint64_t start) : file_(std::move(file)), pos_(start) {}
    void pull(void* out, std::size_t n) override;
    std::uint64_t remainingBound() const override { return file_->size() > pos_ ? file_->size() - pos_ : 0; }
    std::uint64_t position() const { return pos_; }

private:
    SharedFile file_;
    std::uint64_t pos_;
};

}  // namespace pv
