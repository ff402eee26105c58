// Tests of the turntable camera: orbits keep the distance and come back, pans move eye and focus together, dollies scale.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.h"
#include "render/camera_control.h"

using Catch::Contains;

namespace {

double dist(const pv::Vec3d& a, const pv::Vec3d& b) {
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}
double dot(const pv::Vec3d& a, const pv::Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

pv::CameraSpec camera() {
    pv::CameraSpec c;
    c.position = pv::Vec3d{4, 0, 1};
    c.target = pv::Vec3d{1, 0, 1};
    c.up = pv::Vec3d{0, 0, 1};
    return c;
}

}  // namespace

TEST_CASE("an orbit turns about the view-up axis, keeps its distance and returns after a full turn", "[camera]") {
    const pv::CameraSpec c = camera();
    const pv::CameraSpec quarter = pv::orbit(c, 90, 0);
    CHECK(dist(*quarter.position, pv::Vec3d{1, 3, 1}) < 1e-12);  // +x eye turned 90 degrees about +z
    pv::CameraSpec o = pv::orbit(c, 0, 25);
    for (int i = 0; i < 36; ++i) {
        o = pv::orbit(o, 10, 0);
        CHECK(dist(*o.position, *o.target) == Approx(3).epsilon(1e-12));
        const pv::Vec3d view{(*o.target)[0] - (*o.position)[0], (*o.target)[1] - (*o.position)[1], (*o.target)[2] - (*o.position)[2]};
        CHECK(std::abs(dot(view, o.up)) < 1e-12);
        CHECK(dot(o.up, o.up) == Approx(1).epsilon(1e-12));
    }
    o = pv::orbit(o, 0, -25);
    CHECK(dist(*o.position, *c.position) < 1e-9);
    CHECK(*o.target == *c.target);
    // Elevation tilts the up vector with the eye: 90 degrees up looks straight down, up now along -x.
    const pv::CameraSpec top = pv::orbit(c, 0, 90);
    CHECK(dist(*top.position, pv::Vec3d{1, 0, 4}) < 1e-12);
    CHECK(dist(top.up, pv::Vec3d{-1, 0, 0}) < 1e-12);
}

TEST_CASE("pan moves eye and focal point together, and dolly divides their distance", "[camera]") {
    const pv::CameraSpec c = camera();
    const pv::CameraSpec p = pv::pan(c, 0.5, 0.25);
    const double height = 3 * std::tan(15 * M_PI / 180) * 2;  // the view's height at the focal point, fov 30
    // Looking along -x with z up, the camera's right is +y: content moving right and up means the camera moves to
    // -y and down.
    CHECK(dist(*p.position, *c.position) == Approx(height * std::sqrt(0.25 + 0.0625)));
    CHECK(dist(*p.target, *c.target) == Approx(height * std::sqrt(0.25 + 0.0625)));
    CHECK((*p.position)[2] == Approx(1 - 0.25 * height));
    CHECK((*p.position)[1] == Approx(-0.5 * height));
    const pv::CameraSpec d = pv::dolly(c, 2);
    CHECK(dist(*d.position, *d.target) == Approx(1.5));
    CHECK_THROWS_WITH(pv::dolly(c, 0), Contains("a zoom factor must be a positive number"));
    pv::CameraSpec bad = c;
    bad.up = pv::Vec3d{1, 0, 0};
    CHECK_THROWS_WITH(pv::orbit(bad, 10, 0), Contains("parallel to its viewing direction"));
}
