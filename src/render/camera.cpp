// Look-at camera set-up; the far view sits outside the bounding sphere along a fixed oblique direction.
#include "render/camera.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.h"

namespace pv {

namespace {
Vec3d sub(const Vec3d& a, const Vec3d& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double norm(const Vec3d& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
Vec3d cross(const Vec3d& a, const Vec3d& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3d unit(const Vec3d& a) {
    double n = norm(a);
    return {a[0] / n, a[1] / n, a[2] / n};
}
// a scaled by its largest component first, so a vector of 1e-200 or 1e200 has a direction (its norm would under- or
// overflow); a zero or non-finite vector has none: the zero vector comes back.
Vec3d direction(const Vec3d& a) {
    const double m = std::max({std::abs(a[0]), std::abs(a[1]), std::abs(a[2])});
    if (!(m > 0) || !std::isfinite(m)) return {0, 0, 0};
    return unit({a[0] / m, a[1] / m, a[2] / m});
}
std::string text(const Vec3d& a) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%g %g %g", a[0], a[1], a[2]);
    return buf;
}
pvk::vec3 f3(const Vec3d& a) { return pvk::vec3(float(a[0]), float(a[1]), float(a[2])); }
}  // namespace

CameraSpec resolveCamera(const CameraSpec& spec, const Vec3d& lo, const Vec3d& hi) {
    CameraSpec r = spec;
    const Vec3d centre{(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
    const Vec3d target = spec.target ? *spec.target : centre;
    r.target = target;
    if (!spec.position) {
        // Outside the bounding sphere, far enough that the sphere fits the narrower field of view.
        double radius = norm(sub(hi, lo)) / 2;
        double dist = 1.05 * radius / std::sin(spec.fovDeg * M_PI / 360.0);
        Vec3d dir = unit({0.35, -1.0, 0.45});
        r.position = Vec3d{target[0] + dir[0] * dist, target[1] + dir[1] * dist, target[2] + dir[2] * dist};
    }
    return r;
}

CameraSpec closeUpCamera(const Vec3d& lo, const Vec3d& hi) {
    CameraSpec c;
    c.position = Vec3d{lo[0] + 0.3 * (hi[0] - lo[0]), lo[1] + 0.3 * (hi[1] - lo[1]), lo[2] + 0.3 * (hi[2] - lo[2])};
    c.target = Vec3d{lo[0] + 0.5 * (hi[0] - lo[0]), lo[1] + 0.5 * (hi[1] - lo[1]), lo[2] + 0.5 * (hi[2] - lo[2])};
    return c;
}

void setupCamera(const CameraSpec& spec, const Vec3d& lo, const Vec3d& hi, pvk::pv_render_params& p) {
    if (!(spec.fovDeg > 0 && spec.fovDeg < 180)) throw Error("--fov must be between 0 and 180 degrees");
    const CameraSpec r = resolveCamera(spec, lo, hi);
    const Vec3d pos = *r.position, target = *r.target;
    // Relative to the positions' own size, so a domain of 1e-9 or 1e9 units has cameras like any other.
    const Vec3d fwd = direction(sub(target, pos));
    const double size = std::max({norm(sub(hi, lo)), norm(pos), norm(target)});
    if (norm(fwd) == 0 || norm(sub(target, pos)) <= 1e-12 * size)
        throw Error("the camera position and target coincide (" + text(pos) + ")");
    const Vec3d up = direction(spec.up);
    const bool givenUp = spec.up != CameraSpec{}.up;
    if (norm(up) == 0) throw Error("--camera-up must be a non-zero finite vector, got " + text(spec.up));
    Vec3d right = cross(fwd, up);
    if (norm(right) < 1e-9)
        throw Error(givenUp ? "--camera-up " + text(spec.up) + " is parallel to the viewing direction"
                            : "the viewing direction is vertical, along the default up vector 0 0 1: give --camera-up");
    right = unit(right);
    const Vec3d upOrtho = cross(right, fwd);
    p.cam_pos = f3(pos);
    p.cam_forward = f3(fwd);
    p.cam_right = f3(right);
    p.cam_up = f3(upOrtho);
    p.tan_half_fov = float(std::tan(spec.fovDeg * M_PI / 360.0));
}

}  // namespace pv
