// libFuzzer target for .pvb containers, with a mutator that recomputes every checksum after each mutation: plain
// byte flips would only ever test the CRCs, this reaches the header checks, the mask validation and what follows.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "container/pvb_file.h"
#include "container/sparse_source.h"
#include "core/error.h"
#include "core/fields.h"
#include "fuzz_input.h"
#include "pvb_craft.h"

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t maxSize);

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t maxSize,
                                               unsigned int seed) {
    // One time in eight the bytes stay as libFuzzer made them (so the checksum checks keep their coverage).
    size = LLVMFuzzerMutate(data, size, maxSize);
    if (seed % 8 == 0) return size;
    std::string b(reinterpret_cast<const char*>(data), size);
    // Often aim at the mask grid's header, tree and root, where offsets and counts live.
    if (seed % 3 == 0 && b.size() >= sizeof(pv::PvbHeader)) {
        const pv::PvbHeader h = pvcraft::get<pv::PvbHeader>(b, 0);
        if (pvcraft::inside(b, h.maskOffset, 1024)) {
            const std::size_t at = std::size_t(h.maskOffset) + (seed / 3) % 1024 / 4 * 4;
            const std::uint32_t values[] = {0, 1, 2, 3, 8, 32, 0x7fffffff, 0xffffffff, 0x80000000, 4096};
            pvcraft::put<std::uint32_t>(b, at, values[(seed / 4096) % 10]);
        }
    }
    pvcraft::fixChecksums(b);
    std::memcpy(data, b.data(), b.size());
    return b.size();
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    pvfuzz::MemFile mem(data, size);
    try {
        pv::PvbFile file(mem.path());
        // What the renderers and the extraction do with a container that opened: decode the bricks, walk the
        // topology at cells all over the lattice, and lay small ones out densely.
        pv::SparseSource src(file);
        const pv::Dims& d = file.info().lattice.dims;
        for (int n = 0; n < 64; ++n) {
            const pvk::ivec3 c((n * 7919) % d[0], (n * 104729) % d[1], (n * 1299709) % d[2]);
            int on = 0, node = 0;
            if (src.probe(c, on, node) == 1) src.nodeBit(node, c);
            src.cell(c);
            src.scalars(c);
        }
        if (double(d[0]) * d[1] * d[2] <= 1 << 18) pv::denseFields(src);
    } catch (const pv::Error&) {
    }
    return 0;
}
