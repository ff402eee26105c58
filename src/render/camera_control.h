// Turntable camera control for interactive front ends: orbit about the focal point, pan, dolly.
#pragma once
#include "render/camera.h"

namespace pv {

// All of these act on a camera with an explicit position and target (render/camera.h resolveCamera) and keep
// `up` a unit vector orthogonal to the view, as VTK's Azimuth/Elevation with OrthogonalizeViewUp do, so a
// .pvcc written from the result reads back to the same camera in ParaView. A motion whose result a float cannot
// hold (a position beyond 3.4e38, an eye on its focal point) throws pv::Error and leaves the camera unchanged.

// Rotates the eye about the focal point: `azimuthDeg` about the view-up axis, then `elevationDeg` (> 0 raises the
// eye) about the camera's horizontal axis, tilting up with it.
CameraSpec orbit(const CameraSpec& c, double azimuthDeg, double elevationDeg);

// Moves eye and focal point together so that the view's content moves `right` and `up`, in fractions of the view's
// height at the focal point (a mouse drag divided by the window height).
CameraSpec pan(const CameraSpec& c, double right, double up);

// Moves the eye toward the focal point, dividing their distance by `factor` (> 1 zooms in).
CameraSpec dolly(const CameraSpec& c, double factor);

// The spec with up orthogonalised against the view direction (a camera straight from a file or the command line).
CameraSpec orthogonalised(const CameraSpec& c);

}  // namespace pv
