// OpenVDB-side construction of the Mask topology and of the standard NanoVDB export, in one translation unit.
#include "converter/topology.h"

#include <openvdb/openvdb.h>
#include <nanovdb/util/IO.h>
#include <nanovdb/util/OpenToNanoVDB.h>

#include <cstring>
#include <mutex>
#include <fstream>

#include "core/atomic_file.h"
#include "container/brick_codec.h"
#include "core/error.h"

namespace pv {

namespace {

void initOpenVdb() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

// Index space is the cell lattice: voxel (i,j,k) is the cell whose lowest node is (i,j,k).
openvdb::math::Transform::Ptr transformOf(const Lattice& L) {
    openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
    m.preScale(openvdb::Vec3d(L.spacing[0], L.spacing[1], L.spacing[2]));
    m.postTranslate(openvdb::Vec3d(L.origin[0], L.origin[1], L.origin[2]));
    return openvdb::math::Transform::createLinearTransform(m);
}

std::vector<std::uint8_t> bytesOf(const nanovdb::GridHandle<nanovdb::HostBuffer>& h) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(h.data());
    return std::vector<std::uint8_t>(p, p + h.size());
}

}  // namespace

struct TopologyBuilder::Impl {
    openvdb::MaskGrid::Ptr grid;
    openvdb::MaskGrid::Accessor acc;
    explicit Impl(const Lattice& L) : grid(openvdb::MaskGrid::create()), acc(grid->getAccessor()) {
        grid->setName("mask");
        grid->setTransform(transformOf(L));
    }
};

TopologyBuilder::TopologyBuilder(const Lattice& lattice) {
    initOpenVdb();
    impl_ = std::make_unique<Impl>(lattice);
}

TopologyBuilder::~TopologyBuilder() = default;

void TopologyBuilder::activate(int i, int j, int k) { impl_->acc.setValueOn(openvdb::Coord(i, j, k)); }

void TopologyBuilder::touchLeaf(int i, int j, int k) { impl_->acc.touchLeaf(openvdb::Coord(i, j, k)); }

void TopologyBuilder::activateLeaf(int i, int j, int k, const std::uint64_t words[8]) {
    using Mask = openvdb::MaskGrid::TreeType::LeafNodeType::NodeMaskType;
    static_assert(Mask::WORD_COUNT == 8, "an OpenVDB leaf mask of 512 bits in 64-bit words");
    Mask& m = impl_->acc.touchLeaf(openvdb::Coord(i, j, k))->getValueMask();
    for (int x = 0; x < 8; ++x) m.template getWord<Mask::Word>(openvdb::Index(x)) |= words[x];
}

std::vector<std::uint8_t> TopologyBuilder::finish() {
    // Only MaskGrid -> openToNanoVDB makes a NanoVDB Mask grid in 10.0.1 (GridBuilder refuses mask leaves).
    return bytesOf(nanovdb::openToNanoVDB(*impl_->grid));
}

void exportNanoVdb(const std::string& path, const std::vector<std::uint8_t>& maskBuffer, const Lattice& lattice,
                   const std::function<Brick(std::size_t)>& brick, double vUnit, double wUnit) {
    initOpenVdb();
    nanovdb::HostBuffer buf = nanovdb::HostBuffer::create(maskBuffer.size());
    std::memcpy(buf.data(), maskBuffer.data(), maskBuffer.size());
    nanovdb::GridHandle<nanovdb::HostBuffer> maskHandle(std::move(buf));
    const auto* mask = maskHandle.grid<nanovdb::ValueMask>();
    if (!mask) throw Error("the container's mask is not a NanoVDB Mask grid");

    auto xf = transformOf(lattice);
    auto v = openvdb::Vec3fGrid::create(), w = openvdb::Vec3fGrid::create();
    auto vort = openvdb::FloatGrid::create(), swirl = openvdb::FloatGrid::create();
    auto mgrid = openvdb::MaskGrid::create();
    v->setName("v"); w->setName("w"); vort->setName("vorticity"); swirl->setName("swirl"); mgrid->setName("mask");
    for (openvdb::GridBase* g : std::initializer_list<openvdb::GridBase*>{v.get(), w.get(), vort.get(), swirl.get(), mgrid.get()})
        g->setTransform(xf->copy());
    auto va = v->getAccessor(), wa = w->getAccessor();
    auto oa = vort->getAccessor(), sa = swirl->getAccessor();
    auto ma = mgrid->getAccessor();
    const auto* leaves = mask->tree().getFirstLeaf();
    std::uint32_t leafCount = mask->tree().nodeCount(0);
    for (std::uint32_t n = 0; n < leafCount; ++n) {
        Brick b = brick(n);
        const auto& leaf = leaves[n];
        nanovdb::Coord o = leaf.origin();
        for (int k = 0; k < kLeafDim; ++k)
            for (int j = 0; j < kLeafDim; ++j)
                for (int i = 0; i < kLeafDim; ++i) {
                    openvdb::Coord c(o[0] + i, o[1] + j, o[2] + k);
                    if (c[0] >= lattice.dims[0] || c[1] >= lattice.dims[1] || c[2] >= lattice.dims[2]) continue;
                    int q = Brick::node(i, j, k);
                    bool on = leaf.isActive(nanovdb::Coord(c[0], c[1], c[2]));
                    // The bricks hold normalised fields: the grids get the input's values (exactly, powers of two).
                    auto in = [&](int channel, double unit) { return float(double(b.channel(channel)[q]) * unit); };
                    auto vec = [&](int channel, double unit) {
                        return openvdb::Vec3f(in(channel, unit), in(channel + 1, unit), in(channel + 2, unit));
                    };
                    va.setValue(c, vec(PV_CHANNEL_V, vUnit));
                    wa.setValue(c, vec(PV_CHANNEL_W, wUnit));
                    oa.setValue(c, in(PV_CHANNEL_CONTEXT, vUnit));
                    sa.setValue(c, in(PV_CHANNEL_SWIRL, vUnit));
                    if (on) ma.setValueOn(c);
                }
    }
    std::vector<nanovdb::GridHandle<nanovdb::HostBuffer>> handles;
    handles.push_back(nanovdb::openToNanoVDB(*v));
    handles.push_back(nanovdb::openToNanoVDB(*w));
    handles.push_back(nanovdb::openToNanoVDB(*mgrid));
    handles.push_back(nanovdb::openToNanoVDB(*vort));
    handles.push_back(nanovdb::openToNanoVDB(*swirl));
    // NanoVDB's writer seeks past the end of its stream to leave room for the header, which string streams
    // refuse; so it writes the temporary file by name, and AtomicFile only publishes it.
    AtomicFile out(path);
    {
        std::ofstream os(out.tempPath(), std::ios::binary | std::ios::trunc);
        nanovdb::io::writeGrids<nanovdb::HostBuffer, std::vector>(os, handles);
        os.flush();
        if (!os) throw Error("cannot write '" + path + "'");
    }
    out.commit();
}

}  // namespace pv
