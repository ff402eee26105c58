// Spells the `pvcast render` command line that renders a given frame of a command's input: what the viewer prints.
#include <sstream>

#include "cli/command_line.h"
#include "core/error.h"
#include "render/exact_decimal.h"

namespace pv {

namespace {

// Printed cameras and parameters are exactly the frame's.
std::string num(double x) { return exactDecimal(x); }

std::string vec(const Vec3d& v) { return num(v[0]) + " " + num(v[1]) + " " + num(v[2]); }

// POSIX shell quoting: bare when only safe characters, else single quotes.
std::string quote(const std::string& s) {
    if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./,:@%") ==
                          std::string::npos)
        return s;
    std::string q = "'";
    for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    return q + "'";
}

}  // namespace

std::string renderCommandLine(const Command& c, const RenderOptions& o, const std::string& output) {
    const InputOptions& in = c.in;
    const InputOptions din;
    const RenderOptions d;
    std::ostringstream s;
    s << "pvcast render " << quote(in.input);
    if (in.dims != din.dims) s << " --dims " << in.dims[0] << " " << in.dims[1] << " " << in.dims[2];
    if (in.spacing != din.spacing) s << " --spacing " << vec(in.spacing);
    if (in.origin != din.origin) s << " --origin " << vec(in.origin);
    // One --time: the frame's step of a series, or the tornado's parameter.
    if (o.time) s << " --time " << num(*o.time);
    else if (in.time != din.time) s << " --time " << num(in.time);
    if (in.type != din.type) s << " --type " << in.type;
    if (in.endian != din.endian) s << " --endian " << in.endian;
    if (in.components != din.components) s << " --components " << in.components;
    if (!in.array.empty()) s << " --array " << quote(in.array);
    if (!in.grid.empty()) s << " --grid " << quote(in.grid);
    if (in.dt != din.dt) s << " --dt " << num(in.dt);
    if (c.timeSeries) s << " --time-series";
    if (in.series) s << " --series";
    if (in.w != din.w) s << " --w " << quote(in.w);
    if (c.backend != "auto") s << " --backend " << c.backend;
    if (!c.device.empty()) s << " --device " << quote(c.device);
    if (c.vramBudgetMiB > 0) s << " --vram-budget " << num(c.vramBudgetMiB);
    if (c.hostCacheMiB != Command{}.hostCacheMiB) s << " --host-cache " << num(c.hostCacheMiB);
    s << " --width " << o.width << " --height " << o.height;
    if (o.camera.position) s << " --camera-position " << vec(*o.camera.position);
    if (o.camera.target) s << " --camera-target " << vec(*o.camera.target);
    if (o.camera.up != d.camera.up) s << " --camera-up " << vec(o.camera.up);
    if (o.camera.fovDeg != d.camera.fovDeg) s << " --fov " << num(o.camera.fovDeg);
    if (o.radius > 0) s << " --radius " << num(o.radius);
    if (o.background != d.background) s << " --background " << vec(o.background);
    if (o.minSwirl != d.minSwirl) s << " --min-swirl " << num(o.minSwirl);
    if (o.iterations != d.iterations) s << " --iterations " << o.iterations;
    if (o.stepVoxels != d.stepVoxels) s << " --step " << num(o.stepVoxels);
    if (o.skip != d.skip) s << " --skip " << skipName(o.skip);
    if (o.spheres) s << " --tubes sphere";
    if (o.dvr) s << " --dvr on";
    if (o.dvrOpacity != d.dvrOpacity) s << " --dvr-opacity " << num(o.dvrOpacity);
    if (o.dvrColormap != d.dvrColormap) s << " --dvr-colormap " << colormapName(o.dvrColormap);
    if (o.colorBy != d.colorBy) s << " --color-by swirl";
    if (o.colormap != d.colormap) s << " --colormap " << colormapName(o.colormap);
    if (o.colorRange) s << " --color-range " << num((*o.colorRange)[0]) << " " << num((*o.colorRange)[1]);
    if (!o.showCores || !o.showBifurcations)
        s << " --show " << (o.showCores ? "cores" : o.showBifurcations ? "bifurcations" : "none");
    s << " -o " << quote(output);
    return s.str();
}

RenderOptions applyRenderFlags(const Command& c, const RenderOptions& current, const std::vector<std::string>& flags) {
    Command base = c;
    base.render = current;
    CommandLine cli;
    try {
        return frameOptions(cli.parseOnto(base, flags));
    } catch (const CLI::ParseError& e) {
        throw Error(e.what());
    }
}

}  // namespace pv
