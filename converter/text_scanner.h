// Buffered character reading from a file range with an absolute position, for text headers and ASCII data.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "converter/input_file.h"

namespace pv {

class TextScanner {
public:
    TextScanner(SharedFile file, std::uint64_t start, std::uint64_t end);

    int get();   // next byte, or -1 at the end of the range
    int peek();  // next byte without consuming it, or -1
    std::uint64_t position() const { return pos_ - (len_ - at_); }
    void seek(std::uint64_t pos);
    bool atEnd() { return peek() < 0; }

    // Skips whitespace, then reads up to the next whitespace (or `stop`, left unread). False at the end.
    // A word longer than maxLen throws, since that is binary data, not text.
    bool word(std::string& out, std::size_t maxLen = 4096, int stop = -1);
    // The rest of the current line without its "\n" or "\r\n"; false at the end with nothing read.
    bool line(std::string& out, std::size_t maxLen = 1 << 16);
    // Consumes the rest of the current line, newline included (where binary data starts after a header).
    void skipLine();

    const std::string& path() const { return file_->path(); }

private:
    bool fill();

    SharedFile file_;
    std::uint64_t pos_, end_;  // pos_: file offset just past the buffered bytes
    std::vector<unsigned char> buf_;
    std::size_t at_ = 0, len_ = 0;
};

}  // namespace pv
