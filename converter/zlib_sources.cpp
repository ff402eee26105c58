// zlib-backed byte sources; every zlib failure becomes a pv::Error naming the file and the array.
#include "converter/zlib_sources.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>

#include "core/error.h"

namespace pv {

// ---- InflateSource ----------------------------------------------------------------------------

InflateSource::InflateSource(SharedFile file, std::uint64_t start, std::uint64_t skip, std::uint64_t size,
                             std::string what)
    : file_(std::move(file)), start_(start), skip_(skip), size_(size), what_(std::move(what)), z_(new z_stream{}),
      in_(std::size_t(1) << 16) {
    // 32 + MAX_WBITS: accept gzip and zlib headers alike (both appear in NRRD files in the wild).
    if (inflateInit2(z_.get(), 32 + MAX_WBITS) != Z_OK) throw Error(what_ + ": cannot start zlib");
    restart();
}

InflateSource::~InflateSource() { inflateEnd(z_.get()); }

void InflateSource::restart() {
    inflateReset(z_.get());
    z_->avail_in = 0;
    z_->next_in = in_.data();
    filePos_ = start_;
    outPos_ = 0;
}

void InflateSource::inflateInto(unsigned char* out, std::size_t n) {
    std::size_t done = 0;
    while (done < n) {
        if (z_->avail_in == 0) {
            const std::size_t got = file_->readSome(filePos_, in_.data(), in_.size());
            // The stream wanted more input than the file has: cut short, or damage that reads as a longer stream.
            if (got == 0)
                throw Error(what_ + ": compressed data ends after " + std::to_string(outPos_ + done) + " of " +
                            std::to_string(skip_ + size_) + " bytes (truncated or corrupt)");
            filePos_ += got;
            z_->next_in = in_.data();
            z_->avail_in = uInt(got);
        }
        const std::size_t ask = std::min<std::size_t>(n - done, std::size_t(1) << 30);
        z_->next_out = out + done;
        z_->avail_out = uInt(ask);
        const int rc = inflate(z_.get(), Z_NO_FLUSH);
        done += ask - z_->avail_out;
        if (rc == Z_STREAM_END) {
            // Another gzip member may follow (what `cat a.gz b.gz` makes); anything else is the end.
            if (done < n) {
                if (z_->avail_in == 0) {
                    unsigned char peek = 0;
                    if (file_->readSome(filePos_, &peek, 1) == 0)
                        throw Error(what_ + ": compressed data ends after " + std::to_string(outPos_ + done) +
                                    " of " + std::to_string(skip_ + size_) + " bytes (truncated)");
                }
                inflateReset(z_.get());
            }
        } else if (rc == Z_NEED_DICT || rc == Z_DATA_ERROR || rc == Z_MEM_ERROR || rc == Z_STREAM_ERROR) {
            throw Error(what_ + ": corrupt compressed data (zlib: " + (z_->msg ? z_->msg : "error " + std::to_string(rc)) +
                        ")");
        }
        // Z_OK or Z_BUF_ERROR: more input or more room is needed; the loop provides it.
    }
    outPos_ += n;
}

void InflateSource::read(std::uint64_t offset, std::size_t n, unsigned char* out) {
    if (offset > size_ || n > size_ - offset)
        throw Error(what_ + ": read past the end of the data (" + std::to_string(offset + n) + " > " +
                    std::to_string(size_) + " bytes)");
    offset += skip_;
    if (offset < outPos_) restart();
    // Skip forward through a bounded scratch buffer.
    std::vector<unsigned char> scratch;
    while (outPos_ < offset) {
        const std::size_t step = std::size_t(std::min<std::uint64_t>(offset - outPos_, std::uint64_t(1) << 20));
        scratch.resize(step);
        inflateInto(scratch.data(), step);
    }
    inflateInto(out, n);
}

// ---- ZlibBlockSource --------------------------------------------------------------------------

ZlibBlockSource::ZlibBlockSource(std::unique_ptr<ByteSource> compressed, std::uint64_t blockSize,
                                 std::uint64_t lastSize, std::vector<std::uint64_t> compressedSizes, std::string what)
    : compressed_(std::move(compressed)), blockSize_(blockSize), lastSize_(lastSize), sizes_(std::move(compressedSizes)),
      what_(std::move(what)) {
    if (sizes_.empty()) return;
    if (blockSize_ == 0 || lastSize_ > blockSize_)
        throw Error(what_ + ": bad compression header (block size " + std::to_string(blockSize_) +
                    ", last block " + std::to_string(lastSize_) + ")");
    offsets_.resize(sizes_.size() + 1, 0);
    for (std::size_t b = 0; b < sizes_.size(); ++b) {
        if (sizes_[b] > compressed_->size() || offsets_[b] > compressed_->size() - sizes_[b])
            throw Error(what_ + ": compressed blocks need more bytes than the file holds (truncated)");
        if (blockBytes(b) > maxInflated(sizes_[b]))
            throw Error(what_ + ": block " + std::to_string(b) + " claims " + std::to_string(blockBytes(b)) +
                        " bytes from " + std::to_string(sizes_[b]) + " compressed bytes (corrupt header)");
        offsets_[b + 1] = offsets_[b] + sizes_[b];
        total_ += blockBytes(b);
    }
}

std::uint64_t ZlibBlockSource::blockBytes(std::size_t b) const {
    return (b + 1 == sizes_.size() && lastSize_ != 0) ? lastSize_ : blockSize_;
}

void ZlibBlockSource::load(std::size_t b) {
    if (cached_ == b) return;
    cached_ = std::size_t(-1);
    packed_.resize(std::size_t(sizes_[b]));
    compressed_->read(offsets_[b], packed_.size(), packed_.data());
    block_.resize(std::size_t(blockBytes(b)));
    uLongf got = uLongf(block_.size());
    const int rc = uncompress(block_.data(), &got, packed_.data(), uLong(packed_.size()));
    if (rc != Z_OK || got != block_.size())
        throw Error(what_ + ": corrupt zlib data in block " + std::to_string(b) + " (" +
                    (rc == Z_OK ? "inflated to " + std::to_string(got) + " of " + std::to_string(block_.size()) + " bytes"
                                : std::string(zError(rc))) +
                    ")");
    cached_ = b;
}

void ZlibBlockSource::read(std::uint64_t offset, std::size_t n, unsigned char* out) {
    if (offset > total_ || n > total_ - offset)
        throw Error(what_ + ": read past the end of the data (" + std::to_string(offset + n) + " > " +
                    std::to_string(total_) + " bytes)");
    while (n > 0) {
        const std::size_t b = std::size_t(offset / blockSize_);
        load(b);
        const std::size_t in = std::size_t(offset - std::uint64_t(b) * blockSize_);
        const std::size_t take = std::min(n, block_.size() - in);
        std::memcpy(out, block_.data() + in, take);
        out += take;
        offset += take;
        n -= take;
    }
}

}  // namespace pv
