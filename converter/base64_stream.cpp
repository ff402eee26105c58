// Streaming base64 decoder with a small buffer: never holds more text than one 64 KiB chunk.
#include "converter/base64_stream.h"

#include <algorithm>

#include "core/error.h"

namespace pv {

namespace {

int sextet(unsigned char c) {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
}

bool isSpace(unsigned char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

}  // namespace

Base64Stream::Base64Stream(SharedFile file, std::uint64_t start, std::uint64_t end, std::string what)
    : file_(std::move(file)), pos_(start), end_(std::min(end, file_->size())), what_(std::move(what)),
      buf_(std::size_t(1) << 16) {}

std::uint64_t Base64Stream::remainingBound() const {
    const std::uint64_t chars = (end_ - pos_) + (bufLen_ - bufPos_);
    return stopped_ ? 0 : chars / 4 * 3 + 3;
}

bool Base64Stream::fill() {
    if (stopped_ || pos_ >= end_) return false;
    const std::size_t want = std::size_t(std::min<std::uint64_t>(buf_.size(), end_ - pos_));
    bufLen_ = file_->readSome(pos_, buf_.data(), want);
    bufPos_ = 0;
    pos_ += bufLen_;
    if (bufLen_ < want) end_ = pos_;  // the file shrank; the next pull reports the truncation
    return bufLen_ > 0;
}

void Base64Stream::pull(void* out, std::size_t n) {
    auto* dst = static_cast<unsigned char*>(out);
    std::size_t done = 0;
    while (done < n) {
        if (bufPos_ == bufLen_ && !fill())
            throw Error(what_ + ": base64 data ends " + std::to_string(n - done) + " bytes early (truncated)");
        const unsigned char c = buf_[bufPos_];
        const int v = sextet(c);
        if (v >= 0) {
            ++bufPos_;
            bits_ = (bits_ << 6) | std::uint32_t(v);
            nbits_ += 6;
            if (nbits_ >= 8) {
                nbits_ -= 8;
                dst[done++] = static_cast<unsigned char>(bits_ >> nbits_);
                bits_ &= (1u << nbits_) - 1;
            }
        } else if (c == '=') {
            ++bufPos_;
            bits_ = 0;
            nbits_ = 0;
        } else if (isSpace(c)) {
            ++bufPos_;
        } else if (c == '<') {
            stopped_ = true;  // the element's closing tag: the text is over
            bufPos_ = bufLen_;
        } else {
            throw Error(what_ + ": invalid character in base64 data (byte value " + std::to_string(int(c)) + ")");
        }
    }
}

}  // namespace pv
