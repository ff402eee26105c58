// A 64 KiB-buffered text scanner: enough for multi-gigabyte ASCII files without holding them.
#include "converter/text_scanner.h"

#include <algorithm>

#include "core/error.h"

namespace pv {

namespace {
bool isSpace(int c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }
}  // namespace

TextScanner::TextScanner(SharedFile file, std::uint64_t start, std::uint64_t end)
    : file_(std::move(file)), pos_(start), end_(std::min(end, file_->size())), buf_(std::size_t(1) << 16) {}

bool TextScanner::fill() {
    if (pos_ >= end_) return false;
    const std::size_t want = std::size_t(std::min<std::uint64_t>(buf_.size(), end_ - pos_));
    len_ = file_->readSome(pos_, buf_.data(), want);
    at_ = 0;
    pos_ += len_;
    if (len_ < want) end_ = pos_;  // the file shrank under us: treat its new end as the end
    return len_ > 0;
}

int TextScanner::get() {
    if (at_ == len_ && !fill()) return -1;
    return buf_[at_++];
}

int TextScanner::peek() {
    if (at_ == len_ && !fill()) return -1;
    return buf_[at_];
}

void TextScanner::seek(std::uint64_t pos) {
    pos_ = std::min(pos, end_);
    at_ = len_ = 0;
}

bool TextScanner::word(std::string& out, std::size_t maxLen, int stop) {
    out.clear();
    int c;
    while ((c = peek()) >= 0 && isSpace(c)) ++at_;
    while ((c = peek()) >= 0 && !isSpace(c) && c != stop) {
        if (out.size() >= maxLen)
            throw Error("'" + path() + "': a " + std::to_string(maxLen) + "-character word at byte " +
                        std::to_string(position()) + " (binary data where text was expected?)");
        out.push_back(char(c));
        ++at_;
    }
    return !out.empty();
}

bool TextScanner::line(std::string& out, std::size_t maxLen) {
    out.clear();
    int c = get();
    if (c < 0) return false;
    while (c >= 0 && c != '\n') {
        if (out.size() >= maxLen)
            throw Error("'" + path() + "': a line longer than " + std::to_string(maxLen) + " bytes at byte " +
                        std::to_string(position()) + " (binary data where text was expected?)");
        out.push_back(char(c));
        c = get();
    }
    if (!out.empty() && out.back() == '\r') out.pop_back();
    return true;
}

void TextScanner::skipLine() {
    int c;
    while ((c = get()) >= 0 && c != '\n') {
    }
}

}  // namespace pv
