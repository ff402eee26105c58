// Brick encoding: SoA float planes, byte shuffle, one zstd frame per brick; CRC-32 checksums.
#include "container/brick_codec.h"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

#include "core/error.h"

namespace pv {

namespace {

// One compression context per thread, reused: ZSTD_compress would allocate and clear a fresh one for every
// brick, which cost more than compressing the 23 KB itself. The frames are the same bytes either way.
struct CCtxDeleter {
    void operator()(ZSTD_CCtx* c) const { ZSTD_freeCCtx(c); }
};

ZSTD_CCtx* threadContext() {
    thread_local std::unique_ptr<ZSTD_CCtx, CCtxDeleter> ctx(ZSTD_createCCtx());
    if (!ctx) throw Error("zstd: cannot create a compression context");
    return ctx.get();
}

}  // namespace

std::string encodeBrick(const Brick& b, int level) {
    const std::size_t bytes = std::size_t(kBrickFloats) * sizeof(float);
    thread_local std::string shuffled;
    shuffled.resize(bytes);
    const auto* src = reinterpret_cast<const unsigned char*>(b.data.data());
    for (int c = 0; c < kBrickChannels; ++c) {
        const unsigned char* plane = src + std::size_t(c) * kBrickNodes * 4;
        char* dst = &shuffled[std::size_t(c) * kBrickNodes * 4];
        for (int byte = 0; byte < 4; ++byte)
            for (int n = 0; n < kBrickNodes; ++n) dst[byte * kBrickNodes + n] = char(plane[n * 4 + byte]);
    }
    std::string out(ZSTD_compressBound(bytes), '\0');
    std::size_t n = ZSTD_compressCCtx(threadContext(), &out[0], out.size(), shuffled.data(), bytes, level);
    if (ZSTD_isError(n)) throw Error(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
    out.resize(n);
    return out;
}

void decodeBrick(const void* frame, std::size_t size, Brick& out) {
    const std::size_t bytes = std::size_t(kBrickFloats) * sizeof(float);
    unsigned long long content = ZSTD_getFrameContentSize(frame, size);
    if (content != bytes) throw Error("corrupt brick: zstd frame does not hold one brick");
    thread_local std::string shuffled;
    shuffled.resize(bytes);
    std::size_t n = ZSTD_decompress(&shuffled[0], bytes, frame, size);
    if (ZSTD_isError(n) || n != bytes) throw Error("corrupt brick: zstd frame does not decompress");
    out.data.resize(kBrickFloats);
    auto* dst = reinterpret_cast<unsigned char*>(out.data.data());
    for (int c = 0; c < kBrickChannels; ++c) {
        const char* plane = &shuffled[std::size_t(c) * kBrickNodes * 4];
        unsigned char* d = dst + std::size_t(c) * kBrickNodes * 4;
        for (int byte = 0; byte < 4; ++byte)
            for (int i = 0; i < kBrickNodes; ++i) d[i * 4 + byte] = static_cast<unsigned char>(plane[byte * kBrickNodes + i]);
    }
    // The converter stores NaN only as the mark of a node that is no fluid (README, "Solids"): in all three
    // components of w, and of v too unless only w's derivatives failed there; never Inf, never in the scalars, which
    // it sets to 0 there. Anything else would reach the image: such a brick is damaged or forged, whatever its
    // checksum says.
    const float* v = out.channel(PV_CHANNEL_V);
    const float* w = out.channel(PV_CHANNEL_W);
    const float* context = out.channel(PV_CHANNEL_CONTEXT);
    const float* swirl = out.channel(PV_CHANNEL_SWIRL);
    for (int i = 0; i < kBrickNodes; ++i) {
        int nanV = 0, nanW = 0;  // NaN components of v and of w
        for (int c = 0; c < 3; ++c) {
            const float a = v[c * kBrickNodes + i], b = w[c * kBrickNodes + i];
            if (std::isinf(a) || std::isinf(b)) throw Error("corrupt brick: it holds NaN or Inf values");
            nanV += std::isnan(a);
            nanW += std::isnan(b);
        }
        const bool marked = (nanV == 0 || nanV == 3) && (nanW == 0 || nanW == 3) && (nanV == 0 || nanW == 3);
        if (!marked || !std::isfinite(context[i]) || !std::isfinite(swirl[i]))
            throw Error("corrupt brick: it holds NaN or Inf values");
    }
}

std::uint32_t checksum(const void* data, std::size_t size) {
    uLong c = crc32(0L, Z_NULL, 0);
    const auto* p = static_cast<const Bytef*>(data);
    // zlib's length is a uInt: feed large ranges in pieces.
    while (size > 0) {
        uInt n = uInt(std::min<std::size_t>(size, 1u << 30));
        c = crc32(c, p, n);
        p += n;
        size -= n;
    }
    return std::uint32_t(c);
}

}  // namespace pv
