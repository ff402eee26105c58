// Decodes base64 text from a byte range of a file, in order, as VTK XML's binary and appended-base64 data need.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "converter/byte_source.h"

namespace pv {

// Whitespace is skipped. '=' padding ends a group and decoding carries on, because VTK encodes a
// compressed array's header and its blocks as two separately padded base64 runs back to back.
class Base64Stream : public ByteStream {
public:
    // Decodes [start, end) of the file; `what` names the array in messages.
    Base64Stream(SharedFile file, std::uint64_t start, std::uint64_t end, std::string what);
    void pull(void* out, std::size_t n) override;
    std::uint64_t remainingBound() const override;

private:
    bool fill();  // refills the text buffer; false at the end of the range

    SharedFile file_;
    std::uint64_t pos_, end_;
    std::string what_;
    std::vector<unsigned char> buf_;
    std::size_t bufPos_ = 0, bufLen_ = 0;
    std::uint32_t bits_ = 0;
    int nbits_ = 0;
    bool stopped_ = false;  // met a character that ends the text, such as '<'
};

}  // namespace pv
