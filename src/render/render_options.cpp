// Checks render options and fills the kernel's pv_render_params from them.
#include "render/render_options.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <sstream>

#include "container/halo.h"
#include "core/value_histogram.h"
#include "render/annotate.h"
#include "container/strength.h"
#include "core/error.h"
#include "render/exact_decimal.h"

namespace pv {

namespace {
pvk::vec3 f3(const Vec3d& a) { return pvk::vec3(float(a[0]), float(a[1]), float(a[2])); }

const char* const kColormaps[pvk::PV_CMAP_COUNT] = {"ramp", "viridis", "magma", "inferno", "plasma", "cividis"};
}  // namespace

bool RenderOptions::operator==(const RenderOptions& o) const {
    const CameraSpec &a = camera, &b = o.camera;
    return width == o.width && height == o.height && a.position == b.position && a.target == b.target && a.up == b.up &&
           a.fovDeg == b.fovDeg && radius == o.radius && background == o.background && minSwirl == o.minSwirl &&
           iterations == o.iterations && stepVoxels == o.stepVoxels && tolerance == o.tolerance && accept == o.accept &&
           skip == o.skip && spheres == o.spheres && dvr == o.dvr && dvrOpacity == o.dvrOpacity &&
           dvrColormap == o.dvrColormap && colorBy == o.colorBy && colormap == o.colormap && colorRange == o.colorRange &&
           showCores == o.showCores && showBifurcations == o.showBifurcations && minStrength == o.minStrength &&
           contextMax == o.contextMax && time == o.time && outline == o.outline && legend == o.legend && axes == o.axes &&
           cubic == o.cubic;
}

const char* colormapName(int id) { return id >= 0 && id < pvk::PV_CMAP_COUNT ? kColormaps[id] : "unknown"; }

int colormapId(const std::string& name) {
    std::string known;
    for (int i = 0; i < pvk::PV_CMAP_COUNT; ++i) {
        if (name == kColormaps[i]) return i;
        known += std::string(i ? ", " : "") + kColormaps[i];
    }
    throw Error("unknown colormap '" + name + "' (known: " + known + ")");
}

void applyShowList(RenderOptions& o, const std::string& list) {
    o.showCores = o.showBifurcations = false;
    if (list == "none") return;
    std::stringstream items(list);
    for (std::string item; std::getline(items, item, ',');) {
        if (item == "cores") o.showCores = true;
        else if (item == "bifurcations") o.showBifurcations = true;
        else throw Error("lists cores and/or bifurcations (or is none), got '" + list + "'");
    }
}

std::array<double, 2> colorRange(const RenderOptions& o, double contextMax) {
    return o.colorRange ? *o.colorRange : std::array<double, 2>{0.0, contextMax / 2};
}

double tubeRadius(const RenderOptions& o, const Lattice& L) {
    return o.radius > 0 ? o.radius : std::max({L.spacing[0], L.spacing[1], L.spacing[2]});
}

DataScales dataScales(const PvbInfo& info) {
    return {info.fScale, info.vScale, info.contextMax, info.minStrength, info.vUnit, info.contextHigh, info.contextFill};
}

double contextOpacity(const RenderOptions& o, const Lattice& L, const DataScales& s) {
    if (o.dvrOpacity > 0) return o.dvrOpacity;
    if (!(s.contextFill > 0)) return kFallbackOpacity;
    // The longest axis in voxels of the largest spacing, the unit pv_context_tf's extinction is per.
    double extent = 0, voxel = 0;
    for (int a = 0; a < 3; ++a) {
        extent = std::max(extent, (L.dims[a] - 1) * L.spacing[a]);
        voxel = std::max(voxel, L.spacing[a]);
    }
    return std::clamp(kContextDepth / (s.contextFill * std::max(extent / voxel, 1.0)), 1e-4, 1.0 / kCoreVoxels);
}

double contextTop(const RenderOptions& o, const DataScales& s) {
    // A user's maximum is in the input's units; the data's are normalised (DataScales).
    const double unit = s.vUnit > 0 && std::isfinite(s.vUnit) ? s.vUnit : 1;
    return o.contextMax > 0 ? o.contextMax / unit : s.contextHigh > 0 ? s.contextHigh : s.contextMax;
}

double minStrengthOf(const RenderOptions& o, const DataScales& s) { return resolveMinStrength(o.minStrength, s.maskStrength); }

pvk::pv_render_params makeRenderParams(const RenderOptions& o, const Lattice& L, const DataScales& s) {
    if (o.width < 1 || o.height < 1 || o.width > 16384 || o.height > 16384)
        throw Error("--width and --height must be between 1 and 16384");
    if (o.radius < 0 || !std::isfinite(o.radius)) throw Error("--radius must be a positive number of world units");
    if (o.iterations < 1 || o.iterations > 100) throw Error("--iterations must be between 1 and 100");
    if (!(o.stepVoxels >= 0.05 && o.stepVoxels <= 8)) throw Error("--step must be between 0.05 and 8 voxels");
    if (!(o.minSwirl >= 0)) throw Error("--min-swirl must not be negative");
    checkMinStrength(o.minStrength);
    for (double c : o.background)
        if (!(c >= 0 && c <= 1)) throw Error("--background components must lie in [0, 1]");
    pvk::pv_render_params p;
    setupCamera(o.camera, L.origin, L.upper(), p);
    p.width = o.width;
    p.height = o.height;
    p.background = f3(o.background);
    p.box_lo = f3(L.origin);
    p.box_hi = f3(L.upper());
    double hmin = std::min({L.spacing[0], L.spacing[1], L.spacing[2]});
    p.voxel = float(std::max({L.spacing[0], L.spacing[1], L.spacing[2]}));
    p.step = float(o.stepVoxels * hmin);
    p.radius = float(tubeRadius(o, L));
    // The data are normalised (DataScales): what the user gives in the input's units of swirl and vorticity is
    // divided by the velocity unit, the one place it enters.
    const double unit = s.vUnit > 0 && std::isfinite(s.vUnit) ? s.vUnit : 1;
    p.min_swirl = float(o.minSwirl / unit);
    if (o.skip < pvk::PV_SKIP_NONE || o.skip > pvk::PV_SKIP_HDDA) throw Error("--skip must be none, mask or hdda");
    p.skip = o.skip;
    p.tubes = o.spheres ? pvk::PV_TUBE_SPHERE : pvk::PV_TUBE_CYLINDER;
    p.dvr = o.dvr ? 1 : 0;
    if (!(o.contextMax >= 0)) throw Error("--context-max must not be negative");
    const double contextMax = o.contextMax > 0 ? o.contextMax / unit : s.contextMax;
    p.context_max = float(contextTop(o, s));
    // The kernel works in float32: a positive maximum that rounds to 0 there would divide by zero.
    if (o.contextMax > 0 && !(p.context_max >= FLT_MIN && std::isfinite(p.context_max)))
        throw Error("--context-max must lie within float32's range (" + exactDecimal(FLT_MIN * unit) + " to " +
                    exactDecimal(FLT_MAX * unit) + " for this data's units), got " + exactDecimal(o.contextMax));
    if (!(o.dvrOpacity >= 0 && o.dvrOpacity <= 1e6)) throw Error("--dvr-opacity must be a number between 0 and 1e6");
    p.dvr_opacity = float(contextOpacity(o, L, s));
    if (o.colorBy != pvk::PV_COLOR_CLASS && o.colorBy != pvk::PV_COLOR_SWIRL) throw Error("--color-by must be class or swirl");
    if (o.colormap < 0 || o.colormap >= pvk::PV_CMAP_COUNT) throw Error("--colormap names no known colormap");
    if (o.dvrColormap < 0 || o.dvrColormap >= pvk::PV_CMAP_COUNT) throw Error("--dvr-colormap names no known colormap");
    std::array<double, 2> range = colorRange(o, contextMax);
    if (o.colorRange) range = {range[0] / unit, range[1] / unit};
    // Compared as the kernel gets them: a range that rounds to one float would divide by zero there.
    if (!(std::isfinite(range[0]) && std::isfinite(range[1]) && float(range[1]) > float(range[0])))
        throw Error(o.colorRange ? "--color-range needs two finite numbers LO < HI that differ in float32"
                                 : "the default colour range (0 to half the context maximum, " +
                                       exactDecimal(contextMax * unit) + ") is empty in float32: give --color-range");
    p.color_by = o.colorBy;
    p.colormap = o.colormap;
    p.color_lo = float(range[0]);
    p.color_hi = float(range[1]);
    contrastingRange(o.colormap, p.background, p.cmap_lo, p.cmap_hi);
    p.show = (o.showCores ? pvk::PV_SHOW_CORES : 0) | (o.showBifurcations ? pvk::PV_SHOW_BIFURCATIONS : 0);
    p.dvr_colormap = o.dvrColormap;
    p.newton.iterations = o.iterations;
    p.newton.tol = float(o.tolerance);
    p.newton.accept = float(o.accept);
    setResidualScale(p.newton, s.fScale);
    p.newton.min_rate = strengthRate(minStrengthOf(o, s), s.vScale, L);
    p.newton.cubic = o.cubic ? 1 : 0;
    p.newton.max_wander = float(descentWander(newtonWander(p.radius, L), L, o.cubic));
    return p;
}

}  // namespace pv
