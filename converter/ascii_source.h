// ASCII numbers in a file range presented as a ByteSource of host-order doubles (8 bytes per value).
#pragma once
#include <cstdint>
#include <string>

#include "converter/byte_source.h"
#include "converter/text_scanner.h"

namespace pv {

// Numbers are parsed in order, so memory stays bounded for any file size; a backward read restarts at
// the range start. Reading stops at '<' too, which ends VTK XML inline text.
class AsciiNumberSource : public ByteSource {
public:
    // `count` numbers are expected in [start, end); `what` names the array in messages.
    AsciiNumberSource(SharedFile file, std::uint64_t start, std::uint64_t end, std::uint64_t count, std::string what);
    void read(std::uint64_t offset, std::size_t n, unsigned char* out) override;
    std::uint64_t size() const override { return count_ * sizeof(double); }

private:
    double next();

    TextScanner scan_;
    std::uint64_t start_, count_, index_ = 0;
    std::string what_, word_;
};

}  // namespace pv
