// Rotations by Rodrigues' formula in double precision, so a scripted orbit is reproducible to the last bit.
#include "render/camera_control.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace pv {

namespace {

Vec3d add(const Vec3d& a, const Vec3d& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3d sub(const Vec3d& a, const Vec3d& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3d scale(const Vec3d& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const Vec3d& a, const Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3d cross(const Vec3d& a, const Vec3d& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const Vec3d& a) { return std::sqrt(dot(a, a)); }
Vec3d unit(const Vec3d& a) { return scale(a, 1 / norm(a)); }

// v rotated by `deg` about the unit axis k.
Vec3d rotate(const Vec3d& v, const Vec3d& k, double deg) {
    const double a = deg * M_PI / 180, c = std::cos(a), s = std::sin(a);
    return add(add(scale(v, c), scale(cross(k, v), s)), scale(k, dot(k, v) * (1 - c)));
}

void requireExplicit(const CameraSpec& c) {
    if (!c.position || !c.target) throw Error("internal: camera control needs an explicit position and target");
}

// The kernel sees the camera in float: a motion whose result a float cannot hold, or whose eye comes so close to
// the focal point that their difference is lost in float rounding, has no view direction left. Such a motion is
// refused and the camera stays as it was (an orbit of 1e308 degrees made it NaN and a script's `wait` spin forever).
CameraSpec checked(const CameraSpec& r, const char* motion) {
    constexpr double kFloatMax = 3.4e38;
    double scale = 0;
    for (const Vec3d* v : {&*r.position, &*r.target, &r.up})
        for (double x : *v) {
            if (!(std::abs(x) < kFloatMax)) throw Error(std::string(motion) + " would move the camera beyond finite numbers");
            if (v != &r.up) scale = std::max(scale, std::abs(x));
        }
    const double dist = norm(sub(*r.target, *r.position));
    if (!(dist > 1e-30 && dist > 1e-6 * scale))
        throw Error(std::string(motion) + " would bring the camera onto its focal point (no view direction left)");
    return r;
}

}  // namespace

CameraSpec orthogonalised(const CameraSpec& c) {
    requireExplicit(c);
    CameraSpec r = c;
    const Vec3d fwd = unit(sub(*c.target, *c.position));
    const Vec3d right = cross(fwd, c.up);
    if (!(norm(right) >= 1e-9)) throw Error("the camera's up vector is parallel to its viewing direction");
    r.up = unit(cross(unit(right), fwd));
    return r;
}

CameraSpec orbit(const CameraSpec& c, double azimuthDeg, double elevationDeg) {
    CameraSpec r = orthogonalised(c);
    const Vec3d target = *r.target;
    Vec3d eye = sub(*r.position, target);
    eye = rotate(eye, r.up, azimuthDeg);
    // VTK's Elevation axis, the eye vector cross view-up (the camera's left): a positive angle raises the eye.
    const Vec3d axis = unit(cross(eye, r.up));
    eye = rotate(eye, axis, elevationDeg);
    r.up = unit(rotate(r.up, axis, elevationDeg));
    r.position = add(target, eye);
    return checked(r, "the orbit");
}

CameraSpec pan(const CameraSpec& c, double right, double up) {
    CameraSpec r = orthogonalised(c);
    const Vec3d view = sub(*r.target, *r.position);
    const double height = norm(view) * std::tan(r.fovDeg * M_PI / 360.0) * 2;
    const Vec3d x = unit(cross(view, r.up));
    const Vec3d shift = add(scale(x, -right * height), scale(r.up, -up * height));
    r.position = add(*r.position, shift);
    r.target = add(*r.target, shift);
    return checked(r, "the pan");
}

CameraSpec dolly(const CameraSpec& c, double factor) {
    if (!(factor > 0) || !std::isfinite(factor)) throw Error("a zoom factor must be a positive number");
    requireExplicit(c);
    CameraSpec r = c;
    r.position = add(*c.target, scale(sub(*c.position, *c.target), 1 / factor));
    return checked(r, "the zoom");
}

}  // namespace pv
