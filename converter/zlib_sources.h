// Compressed byte sources: a gzip/zlib stream (NRRD "encoding: gzip") and vtkZLibDataCompressor blocks (VTK XML).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "converter/byte_source.h"

struct z_stream_s;

namespace pv {

// Inflates a gzip (or zlib) stream that starts at a file offset; concatenated gzip members are read
// on. Reads must mostly move forward: a backward read restarts from the beginning of the stream.
// `size` is how many uncompressed bytes the header promised; the stream is checked against it as it is read.
class InflateSource : public ByteSource {
public:
    // The first `skip` uncompressed bytes are not part of the data (NRRD's "byte skip").
    InflateSource(SharedFile file, std::uint64_t start, std::uint64_t skip, std::uint64_t size, std::string what);
    ~InflateSource() override;
    InflateSource(const InflateSource&) = delete;
    InflateSource& operator=(const InflateSource&) = delete;
    void read(std::uint64_t offset, std::size_t n, unsigned char* out) override;
    std::uint64_t size() const override { return size_; }

private:
    void restart();
    void inflateInto(unsigned char* out, std::size_t n);

    SharedFile file_;
    std::uint64_t start_, skip_, size_;
    std::string what_;
    std::unique_ptr<z_stream_s> z_;
    std::vector<unsigned char> in_;
    std::uint64_t filePos_ = 0, outPos_ = 0;
};

// The VTK XML block layout: blocks of `blockSize` uncompressed bytes (the last one `lastSize`, 0 meaning
// full), each compressed on its own. Only the blocks a read touches are inflated, so slice reads of a
// large compressed array stay small; the last inflated block is cached for the next, adjacent read.
class ZlibBlockSource : public ByteSource {
public:
    // `compressed` holds the blocks back to back, starting at its offset 0.
    ZlibBlockSource(std::unique_ptr<ByteSource> compressed, std::uint64_t blockSize, std::uint64_t lastSize,
                    std::vector<std::uint64_t> compressedSizes, std::string what);
    void read(std::uint64_t offset, std::size_t n, unsigned char* out) override;
    std::uint64_t size() const override { return total_; }

    // The largest uncompressed size zlib can produce from `compressed` bytes (deflate tops out near 1032:1);
    // a header claiming more is lying, and is refused before anything is allocated for it.
    static std::uint64_t maxInflated(std::uint64_t compressed) { return compressed * 1040 + 1024; }

private:
    std::uint64_t blockBytes(std::size_t b) const;
    void load(std::size_t b);

    std::unique_ptr<ByteSource> compressed_;
    std::uint64_t blockSize_, lastSize_, total_ = 0;
    std::vector<std::uint64_t> sizes_, offsets_;
    std::string what_;
    std::vector<unsigned char> block_, packed_;
    std::size_t cached_ = std::size_t(-1);
};

}  // namespace pv
