// How a memory budget splits into fixed buffers and brick pool slots, and whether a frame must page.
#pragma once
#include <cstddef>
#include <cstdint>

namespace pv {

struct PoolPlan {
    bool inCore = true;     // every brick fits: load each once, no paging
    std::size_t slots = 0;  // pool slots (all leaves when in-core)
    std::uint64_t budget = 0, overhead = 0;  // bytes: the budget, and what besides the pool it must hold
};

// Out-of-core frames (and every Vulkan frame) run in row bands of about this many pixels: a band's rays keep
// their state and pixel records on the device, so those buffers do not grow with the image.
constexpr std::size_t kBandPixels = std::size_t(1) << 18;

// Rows per band for an image `width` wide: a multiple of `granule` (the workgroup height), at least one granule.
int bandRows(int width, int height, int granule = 8);

// Bytes a frame needs besides the pool: topology, page table, request keys, and the pixel records, ray states
// and the two waiting-ray lists of one band. The usage mark per slot is counted with the slot.
std::uint64_t frameOverheadBytes(std::size_t leaves, std::size_t maskBytes, int width, int height);

// Splits `budget`: in-core when all `leaves` bricks fit beside the overhead, else as many slots as fit. Throws
// pv::Error naming the smallest workable budget when fewer than `minSlots` (bricksPerSample) would fit.
PoolPlan planPool(std::uint64_t budget, std::uint64_t overhead, std::size_t leaves, std::size_t minSlots);

// The default device budget: the device-local heap less a quarter (at least 256 MiB) for the driver and
// everyone else.
std::uint64_t defaultDeviceBudget(std::uint64_t heapBytes);

// The default CPU budget: half the physical memory.
std::uint64_t defaultHostBudget();

}  // namespace pv
