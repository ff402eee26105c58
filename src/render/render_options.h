// What a frame is rendered with: camera, image size and the PV ray caster's knobs.
#pragma once
#include <array>
#include <optional>
#include <string>

#include "container/pvb_file.h"
#include "core/fields.h"
#include "core/kernel.h"
#include "render/camera.h"

namespace pv {

struct RenderOptions {
    int width = 512, height = 512;
    CameraSpec camera;
    double radius = 0;       // world units; 0 picks one voxel (the largest spacing)
    Vec3d background{0.08, 0.08, 0.1};
    double minSwirl = 0;     // 1 / time, like the swirling strength it is compared with
    double minStrength = -1; // the strength criterion (fields.h); < 0: the container's, else kDefaultMinStrength
    int iterations = 10;
    double stepVoxels = 0.5; // in units of the smallest spacing
    double tolerance = 1e-5; // Newton stops at |f| <= tolerance * fScale
    double accept = 1e-3;    // and accepts a root at |f| <= accept * fScale
    int skip = pvk::PV_SKIP_HDDA;  // none: Newton everywhere; mask: per-cell filter; hdda: also skip empty nodes
    bool spheres = false;
    bool cubic = true;       // roots and tubes on the tricubic Catmull-Rom reconstruction; false: trilinear
    bool dvr = false;
    double dvrOpacity = 0;   // extinction per voxel at the transfer function's top; 0: from the data (kContextDepth)
    double contextMax = 0;   // the context value at the top of the transfer function; 0: the data's own range
                             // (a high quantile of the vorticity magnitude, value_histogram.h)
    int dvrColormap = pvk::PV_CMAP_RAMP;
    int colorBy = pvk::PV_COLOR_CLASS;  // tubes by line class, or by swirling strength through `colormap`
    int colormap = pvk::PV_CMAP_VIRIDIS;
    // The swirling strengths at the colormap's ends; default 0 to half the peak vorticity magnitude (a solid-body
    // rotation's swirling strength), so the range follows the data's own scale.
    std::optional<std::array<double, 2>> colorRange;
    bool showCores = true, showBifurcations = true;
    std::optional<double> time;  // a series' step: the one stored nearest to this time (none: the first)
    // Annotations drawn over the finished frame (render/annotate.h): the domain box, the colour legend, the axes.
    bool outline = false, legend = false, axes = false;
    bool quiet = true;       // no progress line

    // Whether two frames are the same (a viewer restarts refinement on any change); `quiet` does not count.
    bool operator==(const RenderOptions& o) const;
    bool operator!=(const RenderOptions& o) const { return !(*this == o); }
};

// The tube radius that `o` asks for on lattice L.
double tubeRadius(const RenderOptions& o, const Lattice& L);

// The --skip spelling of a pvk::PV_SKIP_* mode.
inline const char* skipName(int skip) {
    return skip == pvk::PV_SKIP_NONE ? "none" : skip == pvk::PV_SKIP_MASK ? "mask" : "hdda";
}

// What a frame needs to know about its data besides the lattice: the residual unit, rms|v| (the strength
// criterion's unit), the context scalar's peak, and the criterion a container's mask was built with (< 0: none);
// all of the normalised fields, whose v times vUnit is the input's (core/fields.h unitOf). The frame's own numbers
// in the input's units (--min-swirl, --color-range, --context-max) are divided by vUnit once, here.
struct DataScales {
    double fScale = 1, vScale = 1, contextMax = 1, maskStrength = -1, vUnit = 1;
    double contextHigh = 0;  // the context's default top (FieldSet::contextHigh); 0: contextMax
    double contextFill = 0;  // FieldSet::contextFill; 0: unknown, the default opacity is then kFallbackOpacity
};

// The context's extinction per voxel at the transfer function's top: o.dvrOpacity, else the one that makes a ray
// along the lattice's longest axis kContextDepth deep on average (contextFill), at most 1 / kCoreVoxels, else this.
constexpr double kFallbackOpacity = 0.05;
double contextOpacity(const RenderOptions& o, const Lattice& L, const DataScales& s);
DataScales dataScales(const PvbInfo& info);

// The strength criterion a frame uses: the one asked for, else the container's, else the default.
double minStrengthOf(const RenderOptions& o, const DataScales& s);

// The --colormap spellings of the PV_CMAP_* ids: "ramp", "viridis", "magma", "inferno", "plasma", "cividis".
const char* colormapName(int id);
// The id of a colormap name; throws pv::Error naming the known ones.
int colormapId(const std::string& name);
// Sets o.showCores and o.showBifurcations from a --show list ("cores", "bifurcations", both comma-separated, or
// "none"); throws pv::Error whose text follows the option's name ("lists cores and/or ...").
void applyShowList(RenderOptions& o, const std::string& list);

// The context value at the top of the transfer function: o.contextMax, else the data's default range.
double contextTop(const RenderOptions& o, const DataScales& s);

// The swirling strengths a frame maps to the colormap's ends: o.colorRange, else 0 .. contextMax / 2 (o.contextMax
// when given, else the data's peak).
std::array<double, 2> colorRange(const RenderOptions& o, double contextMax);

// Validates `o` and turns it into the kernel's parameter block (throws pv::Error on bad values).
pvk::pv_render_params makeRenderParams(const RenderOptions& o, const Lattice& L, const DataScales& s);
inline pvk::pv_render_params makeRenderParams(const RenderOptions& o, const FieldSet& fs) {
    return makeRenderParams(o, fs.v.lattice, {fs.fScale, fs.vScale, fs.contextMax, -1, fs.vUnit, fs.contextHigh, fs.contextFill});
}

}  // namespace pv
