// OpenVDB input (.vdb): one Vec3f/Vec3d grid, loaded whole (it is sparse; the file's other grids are loaded too, then
// dropped) and densified slab by slab over its active-voxel bounding box. One of the two units that include OpenVDB
// (its headers are slow to compile), with topology.cpp.
#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <istream>
#include <streambuf>
#include <type_traits>
#include <memory>
#include <mutex>
#include <vector>

#include "converter/input_file.h"
#include "converter/reader_formats.h"
#include "converter/text_parse.h"
#include "core/error.h"
#include "core/printable.h"

namespace pv {

namespace {

void initOpenVdb() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

// Grid nodes are voxel indices inside the active bounding box; index (0,0,0) of the slab is bbox.min().
class VdbReader : public VolumeReader {
public:
    VdbReader(const std::string& path, const ReaderOptions& opts, Shape shape);
    void readSlices(int k0, int k1, float* out) override;
    // --mask-array names a scalar, bool or mask grid of the file: a node is fluid where its value is nonzero (on).
    bool hasSolids() const override { return bool(mask_); }
    void readFluid(int k0, int k1, std::uint8_t* out) override;

private:
    template <class GridT>
    void fill(const GridT& grid, const openvdb::CoordBBox& slab, float* out);
    template <class GridT>
    bool fillFluid(const openvdb::CoordBBox& slab, std::uint8_t* out) const;

    openvdb::GridBase::Ptr grid_, mask_;
    openvdb::CoordBBox bbox_;
};

std::string bboxText(const openvdb::CoordBBox& b) {
    return "(" + std::to_string(b.min().x()) + "," + std::to_string(b.min().y()) + "," + std::to_string(b.min().z()) +
           ")-(" + std::to_string(b.max().x()) + "," + std::to_string(b.max().y()) + "," + std::to_string(b.max().z()) +
           ")";
}

// The validated input file as a std::istream for OpenVDB, read with pread through InputFile.
class InputStreamBuf : public std::streambuf {
public:
    explicit InputStreamBuf(const InputFile& f) : file_(f), buf_(std::size_t(1) << 16) {}

protected:
    int_type underflow() override {
        if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
        const std::size_t n = file_.readSome(pos_, buf_.data(), buf_.size());
        if (n == 0) return traits_type::eof();
        setg(buf_.data(), buf_.data(), buf_.data() + n);
        pos_ += n;
        return traits_type::to_int_type(*gptr());
    }
    pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode) override {
        const std::int64_t here = std::int64_t(pos_) - std::int64_t(egptr() - gptr());
        const std::int64_t base = dir == std::ios_base::beg ? 0 : dir == std::ios_base::cur ? here : std::int64_t(file_.size());
        return seekpos(pos_type(base + off), std::ios_base::in);
    }
    pos_type seekpos(pos_type p, std::ios_base::openmode) override {
        if (p < 0 || std::uint64_t(std::streamoff(p)) > file_.size()) return pos_type(off_type(-1));
        pos_ = std::uint64_t(std::streamoff(p));
        setg(buf_.data(), buf_.data(), buf_.data());
        return p;
    }

private:
    const InputFile& file_;
    std::vector<char> buf_;
    std::uint64_t pos_ = 0;
};

VdbReader::VdbReader(const std::string& path, const ReaderOptions& opts, Shape shape) {
    path_ = path;
    // Our own open first: clear messages for a missing file, a FIFO or one that is not a VDB at all.
    const InputFile input(path);
    unsigned char magic[8] = {};
    if (input.readSome(0, magic, 8) != 8 || std::memcmp(magic, "\x20\x42\x44\x56\0\0\0\0", 8) != 0)
        throw Error("'" + path + "' is not an OpenVDB file (bad magic number)");
    // A format newer than this OpenVDB's (or a damaged version word) makes OpenVDB print its own warning and read
    // on; refuse it here in one line instead.
    std::uint32_t format = 0;
    if (input.readSome(8, &format, 4) != 4)
        throw Error("cannot read '" + path + "': it ends inside what OpenVDB expects to read (truncated or damaged)");
    if (format > openvdb::OPENVDB_FILE_VERSION)
        throw Error("'" + path + "' has OpenVDB file format " + std::to_string(format) + ", newer than the " +
                    std::to_string(openvdb::OPENVDB_FILE_VERSION) + " this build reads (or a damaged header)");
    // OpenVDB's reader does not check its stream after each read: past the end of a damaged file it loops on the
    // last size word it read (a metadata count gone wild kept it allocating for minutes). A stream that throws on
    // the first failed read stops it there. io::Stream reads every grid eagerly (delayed loading hangs or faults on
    // a file whose leaf data was cut off); all grids are loaded, then the chosen one kept.
    InputStreamBuf buf(input);
    std::istream in(&buf);
    in.exceptions(std::ios::failbit | std::ios::badbit);
    openvdb::io::Stream stream(in, false);
    const openvdb::GridPtrVecPtr grids = stream.getGrids();
    std::vector<std::string> names, vectors;
    for (const auto& g : *grids) {
        names.push_back(g->getName() + " (" + g->valueType() + ")");
        if (g->isType<openvdb::Vec3SGrid>() || g->isType<openvdb::Vec3DGrid>()) vectors.push_back(g->getName());
    }
    std::string name = opts.grid;
    if (name.empty()) {
        if (vectors.empty()) throw Error("'" + path + "' has no Vec3 grid (grids: " + text::quotedList(names) + ")");
        if (vectors.size() > 1)
            throw Error("'" + path + "' has several Vec3 grids (" + text::quotedList(vectors) + "); pick one with --grid");
        name = vectors[0];
    } else if (std::find(vectors.begin(), vectors.end(), name) == vectors.end()) {
        throw Error("'" + path + "' has no Vec3 grid '" + shown(name) + "' (grids: " + text::quotedList(names) + ")");
    }
    for (const auto& g : *grids)
        if (g->getName() == name && !grid_) grid_ = g;
    if (!opts.maskArray.empty()) {
        for (const auto& g : *grids)
            if (g->getName() == opts.maskArray && !mask_ &&
                (g->isType<openvdb::FloatGrid>() || g->isType<openvdb::DoubleGrid>() || g->isType<openvdb::Int32Grid>() ||
                 g->isType<openvdb::BoolGrid>() || g->isType<openvdb::MaskGrid>()))
                mask_ = g;
        if (!mask_)
            throw Error("'" + path + "' has no float, double, int32, bool or mask grid '" + shown(opts.maskArray) +
                        "' for --mask-array (grids: " + text::quotedList(names) + ")");
        if (mask_->transform() != grid_->transform())
            throw Error("'" + path + "': mask grid '" + shown(opts.maskArray) + "' does not share grid '" + name +
                        "''s transform");
    }

    const openvdb::math::Transform& xf = grid_->transform();
    if (!xf.isLinear()) throw Error("'" + path + "': grid '" + name + "' has a non-linear (frustum) transform; unsupported");
    const openvdb::Mat4d m = xf.baseMap()->getAffineMap()->getMat4();
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            if (r != c ? std::abs(m(r, c)) > 1e-12 * std::abs(m(r, r)) : !(m(r, r) > 0))
                throw Error("'" + path + "': grid '" + name +
                            "' is rotated, sheared or mirrored; only axis-aligned positive-scale transforms are supported");

    bbox_ = grid_->evalActiveVoxelBoundingBox();
    if (bbox_.empty()) throw Error("'" + path + "': grid '" + name + "' has no active voxels");
    const openvdb::Coord dim = bbox_.dim();  // int32 per axis; an overflowing extent shows up as <= 0
    lattice_.dims = {dim.x(), dim.y(), dim.z()};
    const openvdb::Vec3d o = xf.indexToWorld(bbox_.min());
    lattice_.origin = {o.x(), o.y(), o.z()};
    lattice_.spacing = {m(0, 0), m(1, 1), m(2, 2)};
    components_ = 3;
    checkLattice(path, lattice_, 3, shape);
    description_ = "OpenVDB " + grid_->valueType() + " grid '" + name + "', active bbox " + bboxText(bbox_);
}

template <class GridT>
void VdbReader::fill(const GridT& grid, const openvdb::CoordBBox& slab, float* out) {
    // Dense wraps `out` directly (Vec3f is three packed floats); copyToDense writes every voxel of the
    // slab, background where the tree has no value, and converts Vec3d to Vec3f on the way.
    openvdb::tools::Dense<openvdb::Vec3f, openvdb::tools::LayoutXYZ> dense(slab, reinterpret_cast<openvdb::Vec3f*>(out));
    openvdb::tools::copyToDense(grid, dense, false);
}

void VdbReader::readSlices(int k0, int k1, float* out) {
    checkSliceRange(k0, k1);
    if (k0 == k1) return;
    static_assert(sizeof(openvdb::Vec3f) == 3 * sizeof(float), "Vec3f must be three packed floats");
    const openvdb::Coord lo = bbox_.min().offsetBy(0, 0, k0);
    const openvdb::Coord hi(bbox_.max().x(), bbox_.max().y(), bbox_.min().z() + k1 - 1);
    const openvdb::CoordBBox slab(lo, hi);
    try {
        if (auto s = openvdb::gridConstPtrCast<openvdb::Vec3SGrid>(grid_))
            fill(*s, slab, out);
        else if (auto d = openvdb::gridConstPtrCast<openvdb::Vec3DGrid>(grid_))
            fill(*d, slab, out);
    } catch (const std::exception& e) {
        throw Error("cannot read '" + path_ + "': " + e.what());
    }
}

template <class GridT>
bool VdbReader::fillFluid(const openvdb::CoordBBox& slab, std::uint8_t* out) const {
    auto g = openvdb::gridConstPtrCast<GridT>(mask_);
    if (!g) return false;
    auto acc = g->getConstAccessor();
    std::size_t q = 0;
    for (int z = slab.min().z(); z <= slab.max().z(); ++z)
        for (int y = slab.min().y(); y <= slab.max().y(); ++y)
            for (int x = slab.min().x(); x <= slab.max().x(); ++x, ++q) {
                const openvdb::Coord c(x, y, z);
                if constexpr (std::is_same_v<GridT, openvdb::MaskGrid>) out[q] = acc.isValueOn(c) ? 1 : 0;
                else out[q] = acc.getValue(c) != typename GridT::ValueType(0) ? 1 : 0;
            }
    return true;
}

void VdbReader::readFluid(int k0, int k1, std::uint8_t* out) {
    checkSliceRange(k0, k1);
    if (!mask_) return VolumeReader::readFluid(k0, k1, out);
    if (k0 == k1) return;
    const openvdb::CoordBBox slab(bbox_.min().offsetBy(0, 0, k0),
                                  openvdb::Coord(bbox_.max().x(), bbox_.max().y(), bbox_.min().z() + k1 - 1));
    fillFluid<openvdb::FloatGrid>(slab, out) || fillFluid<openvdb::DoubleGrid>(slab, out) ||
        fillFluid<openvdb::Int32Grid>(slab, out) || fillFluid<openvdb::BoolGrid>(slab, out) ||
        fillFluid<openvdb::MaskGrid>(slab, out);
}

}  // namespace

std::unique_ptr<VolumeReader> openVdbVolume(const std::string& path, const ReaderOptions& opts, Shape shape) {
    initOpenVdb();
    try {
        return std::make_unique<VdbReader>(path, opts, shape);
    } catch (const Error&) {
        throw;
    } catch (const std::ios_base::failure&) {
        throw Error("cannot read '" + path + "': it ends inside what OpenVDB expects to read (truncated or damaged)");
    } catch (const std::bad_alloc&) {
        // OpenVDB sizes its buffers from the file's own words: a damaged one asks for more than any machine has.
        throw Error("cannot read '" + path + "': OpenVDB could not allocate what the file claims to hold (damaged?)");
    } catch (const openvdb::Exception& e) {
        throw Error("cannot read '" + path + "': " + e.what());
    } catch (const std::exception& e) {
        throw Error("cannot read '" + path + "': " + e.what());
    }
}

}  // namespace pv
