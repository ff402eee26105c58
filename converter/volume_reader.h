// Streaming field readers for the converter: open any supported input, then read it a few z-slices at a time.
#pragma once
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/grid.h"

namespace pv {

// What headerless or multi-field inputs need from the command line.
struct ReaderOptions {
    Dims dims{0, 0, 0};
    Vec3d origin{0, 0, 0};
    Vec3d spacing{1, 1, 1};
    bool haveDims = false;
    enum class Type { Float32, Float64 } rawType = Type::Float32;  // raw only
    bool bigEndian = false;                                        // raw only
    int components = 3;                                            // raw only: values per node
    std::string array;  // .vti / .vtk: which point array (default: the only 3-component one)
    std::string grid;   // .vdb: which Vec3 grid (default: the only one)
    // Which nodes hold flow (--mask-array): a point or cell array of a .vti or a grid of a .vdb by name, else a
    // scalar file on the lattice (NRRD, raw); nonzero is fluid. Empty: VTK's own blanking arrays where a .vti has them.
    std::string maskArray;
    double dt = 1;      // 2D time series: spacing of the stacked time axis
};

// One open input. Not thread-safe: use a reader from one thread at a time (open one per thread if needed).
class VolumeReader {
public:
    virtual ~VolumeReader() = default;
    const Lattice& lattice() const { return lattice_; }
    int components() const { return components_; }
    // What was opened, for logs: e.g. "NRRD float little-endian gzip".
    const std::string& description() const { return description_; }
    // The simulation time of a frame whose file records it (Gerris, a NRRD "time:=" key); NaN otherwise.
    double time() const { return time_; }

    // Reads z-slices [k0, k1) into out: components() floats per node, x fastest, then y, then z.
    // Calls should come with non-decreasing k0: sequential decoders (gzip, ASCII) serve a backward
    // call by starting over, which is correct but slow.
    virtual void readSlices(int k0, int k1, float* out) = 0;

    // Which nodes of slices [k0, k1) hold flow (1) and which do not (0): a Gerris solid's, a --mask-array's, VTK's
    // blanking. A reader that knows of no such nodes (hasSolids() false) calls every node fluid.
    virtual bool hasSolids() const { return false; }
    virtual void readFluid(int k0, int k1, std::uint8_t* out);

protected:
    // Throws pv::Error unless 0 <= k0 <= k1 <= dims[2].
    void checkSliceRange(int k0, int k1) const;

    Lattice lattice_;
    int components_ = 3;
    std::string description_;
    std::string path_;  // the file named in error messages
    double time_ = std::numeric_limits<double>::quiet_NaN();
};

// Opens raw (.raw/.bin/.dat or any file when dims are given), NRRD (.nhdr/.nrrd), legacy VTK (.vtk),
// VTK XML ImageData (.vti) or OpenVDB (.vdb), by extension and then by content. Validates the header,
// the dims and the data size against the file before any large allocation; throws pv::Error.
// Memory: raw, NRRD, legacy VTK and raw-appended .vti (compressed or not) stream from the file;
// base64 .vti arrays (inline binary or appended base64) are decoded into memory at open (zlib blocks
// stay compressed until read); a .vdb file's grids are all loaded whole, which costs their sparse size.
std::unique_ptr<VolumeReader> openVolume(const std::string& path, const ReaderOptions& opts);

// Stacks 2D frames (each a file openVolume understands, with dims NX NY 1 and 2 or 3 components) into the
// space-time field v = (u, v, 1): frame k becomes z-slice k, with z spacing opts.dt, starting at frame 0's
// z origin. All frames must share one lattice. Frames are opened again as their slices are read, so only
// one frame's reader is alive at a time.
// Frames that record their time (Gerris) must be opts.dt apart, and the time axis then starts at frame 0's time.
std::unique_ptr<VolumeReader> openTimeSeries(const std::vector<std::string>& framePaths, const ReaderOptions& opts);

// The same stacking over frames from any source: open(k) returns frame k's reader, names[k] is its name in
// messages (a file with several time steps serves them this way).
using FrameOpener = std::function<std::unique_ptr<VolumeReader>(std::size_t k)>;
std::unique_ptr<VolumeReader> openFrameStack(const std::vector<std::string>& names, FrameOpener open,
                                             const ReaderOptions& opts);

// A glob(3) pattern, a comma-separated list, or "@file" naming a text file with one path per line
// ('#' starts a comment; relative paths are relative to that file's directory); sorted naturally, so
// frame2 comes before frame10. Throws pv::Error when nothing matches.
std::vector<std::string> expandFrameList(const std::string& globOrList);

// The whole grid in memory, for small inputs and tests.
Grid readVolume(VolumeReader& reader);

// What NaN and Inf in the data mean: refused (counted, for the caller to refuse), replaced by 0 (convert --nan
// zero), or the marks of nodes that are no fluid (--nan-as-solid).
enum class NanPolicy { Refuse, Zero, Solid };
struct MarkCounts {
    std::uint64_t nonFinite = 0;   // values refused or replaced
    std::uint64_t solidNodes = 0;  // nodes marked as no fluid
};
// Reads slices [k0, k1) of a 3-component field and marks its nodes that are no fluid, the ones the reader knows and,
// under NanPolicy::Solid, those holding NaN or Inf, by NaN in all three components: that one mark is what the
// derivation, the mask, the extraction and the kernel leave out (README, "Solids").
MarkCounts readMarked(VolumeReader& reader, int k0, int k1, float* out, NanPolicy nan);

}  // namespace pv
