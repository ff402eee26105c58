// The look-at pinhole camera, and the default far view that frames a whole domain.
#pragma once
#include <optional>

#include "core/grid.h"
#include "core/kernel.h"

namespace pv {

struct CameraSpec {
    std::optional<Vec3d> position;  // default: the far view
    std::optional<Vec3d> target;    // default: the domain's centre
    Vec3d up{0, 0, 1};
    double fovDeg = 30;
};

// The spec with the defaults filled in for a domain [lo, hi]: the far view's position, the domain's centre. A
// frame rendered with the result equals one rendered with the spec (the same doubles reach setupCamera).
CameraSpec resolveCamera(const CameraSpec& spec, const Vec3d& lo, const Vec3d& hi);

// The benchmarks' close-up: from 30% along the domain's diagonal, looking at its centre.
CameraSpec closeUpCamera(const Vec3d& lo, const Vec3d& hi);

// Fills the camera fields of `p` (cam_*, tan_half_fov) for a domain [lo, hi]. Throws on a degenerate view.
void setupCamera(const CameraSpec& spec, const Vec3d& lo, const Vec3d& hi, pvk::pv_render_params& p);

}  // namespace pv
