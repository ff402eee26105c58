// Streaming ASCII number parsing with from_chars: strict (a stray word is an error), locale-free.
#include "converter/ascii_source.h"

#include <charconv>
#include <cstring>

#include "core/error.h"

namespace pv {

AsciiNumberSource::AsciiNumberSource(SharedFile file, std::uint64_t start, std::uint64_t end, std::uint64_t count,
                                     std::string what)
    : scan_(std::move(file), start, end), start_(start), count_(count), what_(std::move(what)) {}

double AsciiNumberSource::next() {
    if (!scan_.word(word_, 512, '<'))
        throw Error(what_ + ": ASCII data ends after " + std::to_string(index_) + " of " + std::to_string(count_) +
                    " values (truncated)");
    const char* b = word_.data();
    if (*b == '+') ++b;
    double v = 0;
    auto r = std::from_chars(b, word_.data() + word_.size(), v);
    // from_chars reports out-of-range values (1e999) as an error; they are not numbers a float can hold either.
    if (r.ec != std::errc() || r.ptr != word_.data() + word_.size())
        throw Error(what_ + ": '" + word_ + "' is not a number (value " + std::to_string(index_) + ")");
    ++index_;
    return v;
}

void AsciiNumberSource::read(std::uint64_t offset, std::size_t n, unsigned char* out) {
    if (offset % sizeof(double) || n % sizeof(double))
        throw Error(what_ + ": misaligned read of ASCII values");
    const std::uint64_t first = offset / sizeof(double), values = n / sizeof(double);
    if (first > count_ || values > count_ - first)
        throw Error(what_ + ": read past the end of the data (" + std::to_string(first + values) + " > " +
                    std::to_string(count_) + " values)");
    if (first < index_) {
        scan_.seek(start_);
        index_ = 0;
    }
    while (index_ < first) next();
    for (std::uint64_t i = 0; i < values; ++i) {
        const double v = next();
        std::memcpy(out + i * sizeof(double), &v, sizeof(double));
    }
}

}  // namespace pv
