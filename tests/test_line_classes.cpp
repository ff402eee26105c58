// Classes along a line: one clean change where the discriminant changes sign, in the render and in extract.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/dense_source.h"
#include "core/extract.h"
#include "core/mask.h"
#include "render/cpu_renderer.h"
#include "render/render_options.h"

namespace {

// v = (0.3 x + y, 0.3 y - z x, 1): on the axis x = y = 0, v = (0, 0, 1) and a = Jv = (0, -x, 0) = 0, so the axis is a
// PV line, and J's spatial block [[0.3, 1], [-z, 0.3]] has eigenvalues 0.3 +- sqrt(-z): a vortex coreline for z > 0,
// a bifurcation line for z < 0, the discriminant changing sign at z = 0. The fields are polynomials of degree 2, which
// the fourth-order differences and the cubic reconstruction reproduce exactly.
pv::FieldSet classChange() {
    pv::Lattice L;
    L.dims = {33, 33, 33};
    L.spacing = {1.0 / 16, 1.0 / 16, 1.0 / 16};
    // The axis off the lattice's edges: a line lying along cell edges is also found by the faces that contain it,
    // and extract cuts it into two-point pieces there (a chaining problem of its own, not this test's).
    L.origin = {-1 + 0.3 / 16, -1 + 0.45 / 16, -1};
    pv::Grid v(L, 3);
    for (int k = 0; k < 33; ++k)
        for (int j = 0; j < 33; ++j)
            for (int i = 0; i < 33; ++i) {
                const pv::Vec3d p = L.world(i, j, k);
                float* q = v.at(i, j, k);
                q[0] = float(0.3 * p[0] + p[1]);
                q[1] = float(0.3 * p[1] - p[2] * p[0]);
                q[2] = 1.0f;
            }
    return pv::deriveFields(v, pv::WChoice::parse("a"));
}

const double kBand = 2.0 / 16;  // two voxels either side of z = 0, where J's complex pair is within the dead band

}  // namespace

TEST_CASE("extract classifies the points of a line consistently: one change, at the discriminant's sign change", "[classes]") {
    pv::FieldSet fs = classChange();
    for (bool cubic : {true, false}) {
        pv::ExtractOptions eo;
        eo.cubic = cubic;
        pv::ExtractResult r = pv::extractLines(fs, pv::computeFaceFlags(fs), eo);
        const pv::PolyLine* axis = nullptr;
        for (const pv::PolyLine& l : r.lines)
            if (l.points.size() > 20 && std::abs(l.points[0][0]) < 1e-3 && std::abs(l.points[0][1]) < 1e-3) axis = &l;
        INFO((cubic ? "cubic" : "linear") << ": " << r.lines.size() << " lines");
        REQUIRE(axis != nullptr);
        int changes = 0, wrong = 0;
        for (std::size_t i = 0; i < axis->points.size(); ++i) {
            const double z = axis->points[i][2];
            if (i > 0) changes += axis->cls[i] != axis->cls[i - 1];
            if (std::abs(z) > kBand) wrong += axis->cls[i] != (z > 0 ? 1 : 0);
        }
        CHECK(changes == 1);
        CHECK(wrong == 0);
    }
}

TEST_CASE("every tube pixel takes the class of its place on the line: one clean band, no patches", "[classes]") {
    pv::FieldSet fs = classChange();
    pv::RenderOptions o;
    o.width = 120;
    o.height = 200;
    o.camera.position = pv::Vec3d{1.2, -1.6, 0.2};
    o.camera.target = pv::Vec3d{0, 0, 0};
    o.camera.fovDeg = 55;
    o.radius = 0.1;
    pvk::pv_render_params p = pv::makeRenderParams(o, fs);
    pv::PvMask mask = pv::computeMask(fs, p.radius, p.newton.min_rate);
    pv::DenseSource src(fs, &mask);
    pv::Image img = pv::renderCpu(src, src.grid(), p);
    int tube = 0, wrong = 0, cores = 0;
    for (int y = 0; y < o.height; ++y)
        for (int x = 0; x < o.width; ++x) {
            const std::size_t i = std::size_t(y) * o.width + x;
            if (img.cls[i] == pvk::PV_CLASS_NONE) continue;
            const pvk::vec3 h = p.cam_pos + pvk::pv_camera_ray(p, x, y) * img.depth[i];
            // Only the axis's tube (other PV lines of this field lie far from it).
            if (std::hypot(h.x, h.y) > 1.5 * p.radius) continue;
            ++tube;
            cores += img.cls[i] == pvk::PV_CLASS_CORE;
            // The foot point of a hit on the axis's tube has the hit's own z.
            if (std::abs(h.z) > kBand) wrong += img.cls[i] != (h.z > 0 ? pvk::PV_CLASS_CORE : pvk::PV_CLASS_BIFURCATION);
        }
    INFO("axis tube pixels " << tube << ", cores " << cores << ", wrong class " << wrong);
    CHECK(tube > 2000);
    CHECK(cores > tube / 4);
    CHECK(cores < 3 * tube / 4);
    CHECK(wrong == 0);
}

TEST_CASE("the class test's dead band has no units: J and c J classify alike", "[classes]") {
    using pvk::vec3;
    // Eigenvalues 0 and 0.3 +- sqrt(-z): at z = 1e-6 the pair's imaginary part is 0.001, a discriminant 1.5e-4 of its
    // terms (inside the band), at z = 0.05 it is 0.22.
    for (double z : {1e-6, 0.05})
        for (float c : {1e-6f, 1.0f, 1e6f}) {
            float swirl = 0;
            int cls = pvk::pv_classify(vec3(0.3f * c, float(-z) * c, 0), vec3(c, 0.3f * c, 0), vec3(0, 0, 0), swirl);
            INFO("z " << z << ", scale " << c);
            CHECK(cls == (z > 0.01 ? pvk::PV_CLASS_CORE : pvk::PV_CLASS_BIFURCATION));
        }
}
