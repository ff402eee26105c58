// Tube fidelity benchmark: pixels drawn outside the tubes and holes, against exact lines or extracted ones, and frame
// times, for the cubic and trilinear reconstructions and an older pvcast, side by side in one run.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench_common.h"
#include "container/extract_lines.h"
#include "converter/field_io.h"
#include "core/extract.h"
#include "core/generators.h"
#include "core/mask.h"
#include "input/input.h"
#include "input/scene.h"
#include "render/png_write.h"
#include "line_accuracy.h"
#include "tube_fidelity.h"

namespace {

using pvbench::Json;
using pvbench::num;

using pvbench::ExactLine;
const std::vector<ExactLine> kStuart = pvbench::exactLinesOf("stuart");
const std::vector<ExactLine> kMovingCenter = pvbench::exactLinesOf("moving-center");
const std::vector<ExactLine> kBurgersAxis = pvbench::exactLinesOf("burgers");

struct View {
    std::string name;      // file names and JSON
    std::string input;     // a data set name or a file
    int dims;              // for data sets
    pv::Vec3d from, at;
    double fov;
    int width, height;
    std::vector<ExactLine> exact;  // closed-form lines; empty: the cubic extraction is the reference
    bool coresOnly;
};

std::vector<View> views(const pvbench::TubesOptions& a) {
    const pv::Vec3d issueFrom{0.5, 0.3, 0.9}, issueAt{0.5, 0.5, 0.5};
    std::vector<View> v = {
        {"tornado128", "tornado", 128, issueFrom, issueAt, 30, 600, 400, {}, false},
        {"tornado128-core", "tornado", 128, {0.62, 0.40, 0.70}, {0.54, 0.466, 0.668}, 30, 400, 300, {}, false},
        {"tornado128-ring", "tornado", 128, {0.30, 0.62, 0.45}, {0.24, 0.755, 0.334}, 30, 400, 300, {}, false},
    };
    if (a.quick) return v;
    v.push_back({"tornado256", "tornado", 256, issueFrom, issueAt, 30, 600, 400, {}, false});
    v.push_back({"stuart-close", "stuart", 128, {0.3, -0.45, 1.9}, {2.0, 0.0, 2.0}, 30, 400, 300, kStuart, false});
    v.push_back({"moving-center-close", "moving-center", 64, {1.0, -1.2, 1.6}, {0.5, 0.5, 2.0}, 30, 400, 300,
                 kMovingCenter, false});
    v.push_back({"burgers-stagnation", "burgers", 64, {0.5, -0.4, 0.25}, {0, 0, 0}, 30, 400, 300,
                 kBurgersAxis, true});
    if (!a.sphere.empty()) {
        v.push_back({"sphere", a.sphere, 0, {0.5, -0.5, 0.32}, {0.1, 0, 0}, 28, 900, 560, {}, false});
        v.push_back({"sphere-ring", a.sphere, 0, {0.25, -0.22, 0.12}, {0.15, 0, 0}, 30, 500, 400, {}, false});
    }
    return v;
}

pv::InputOptions inputOf(const View& v) {
    pv::InputOptions in;
    in.input = v.input;
    if (v.dims > 0) in.dims = {v.dims, v.dims, v.dims};
    return in;
}

pv::RenderOptions frameOf(const View& v, bool cubic) {
    pv::RenderOptions o;
    o.width = v.width;
    o.height = v.height;
    o.camera.position = v.from;
    o.camera.target = v.at;
    o.camera.fovDeg = v.fov;
    o.background = {0, 0, 0};
    o.cubic = cubic;
    o.showBifurcations = !v.coresOnly;
    return o;
}

std::string flags(const View& v) {
    std::ostringstream s;
    s << v.input;
    if (v.dims > 0) s << " --dims " << v.dims << " " << v.dims << " " << v.dims;
    s << " --dvr off --background 0 0 0 --width " << v.width << " --height " << v.height << " --camera-position "
      << v.from[0] << " " << v.from[1] << " " << v.from[2] << " --camera-target " << v.at[0] << " " << v.at[1] << " "
      << v.at[2] << " --fov " << v.fov << " --backend cpu";
    if (v.coresOnly) s << " --show cores";
    return s.str();
}

// The reference lines: exact where known, else the cubic extraction (polylines through the cells' face points).
std::vector<pvbench::RefLine> reference(const View& v, const pv::FieldSet& fs) {
    std::vector<pvbench::RefLine> ref;
    const pv::Lattice& L = fs.v.lattice;
    for (const ExactLine& l : v.exact) ref.push_back(pvbench::straightLine(l.p, l.d, L.origin, L.upper()));
    if (!v.exact.empty()) return ref;
    pv::FaceFlags faces = pv::computeFaceFlags(fs);
    pv::keepStrongFaces(faces, fs, pv::strengthRate(pv::kDefaultMinStrength, fs.vScale, L));
    for (const pv::PolyLine& l : pv::extractLines(fs, faces).lines) ref.push_back({l.points, l.closed});
    return ref;
}

Json fidelityJson(const pvbench::TubeFidelity& f) {
    Json j;
    j["exact_area_px"] = f.area;
    j["drawn_px"] = f.drawn;
    j["outside_px"] = f.outside;
    j["holes_px"] = f.holes;
    j["outside_fraction"] = num(f.outsideFraction(), "%.5f");
    j["holes_fraction"] = num(f.holeFraction(), "%.5f");
    return j;
}

// `pvcast extract NAME --dims N N N --w W` with either reconstruction against the exact lines (line_accuracy.h).
Json lineAccuracy(const std::string& name, int n, const std::string& w) {
    pv::InputOptions in;
    in.input = name;
    in.dims = {n, n, n};
    in.w = w;
    const pv::FieldSet fs = pv::loadFields(in, false);
    Json row;
    row["data_set"] = name;
    row["dims"] = n;
    row["w"] = w;
    for (bool cubic : {true, false}) {
        const pvbench::LineAccuracy a = pvbench::lineAccuracy(fs, pvbench::exactLinesOf(name), cubic);
        Json j;
        j["points_on_exact_lines"] = a.onExact;
        j["points_elsewhere"] = a.elsewhere;
        j["p50_voxels"] = num(a.p50, "%.5f");
        j["p95_voxels"] = num(a.p95, "%.5f");
        j["max_voxels"] = num(a.max, "%.5f");
        j["extract_seconds"] = num(a.seconds, "%.3f");
        row[cubic ? "cubic" : "linear"] = j;
    }
    return row;
}

// Runs the older binary on the view: its PNG and the ray casting's seconds from its -v line; false with its last
// line in `error` where it fails (an older pvcast may not know a data set).
bool runBefore(const std::string& bin, const View& v, const std::string& png, double& seconds, std::string& error) {
    const std::string log = png + ".log";
    const std::string cmd = bin + " render " + flags(v) + " -v -o " + png + " > " + log + " 2>&1";
    const bool ok = std::system(cmd.c_str()) == 0;
    std::ifstream in(log);
    std::string line;
    seconds = NAN;
    while (std::getline(in, line)) {
        error = line;
        const auto at = line.find("render (cpu");
        if (at == std::string::npos) continue;
        const auto colon = line.find("): ", at);
        if (colon != std::string::npos) seconds = std::stod(line.substr(colon + 3));
    }
    std::filesystem::remove(log);
    return ok;
}

// Left the older binary's image, then the cubic and the trilinear ones.
void sideBySide(const std::string& path, const std::vector<std::vector<std::uint8_t>>& images, int w, int h) {
    const int n = int(images.size()), gap = 4;
    const int W = n * w + (n - 1) * gap;
    std::vector<std::uint8_t> out(std::size_t(W) * h * 4, 255);
    for (int k = 0; k < n; ++k)
        for (int y = 0; y < h; ++y)
            std::copy_n(&images[std::size_t(k)][std::size_t(y) * w * 4], std::size_t(w) * 4,
                        &out[(std::size_t(y) * W + std::size_t(k) * (w + gap)) * 4]);
    pv::writePng(path, W, h, out);
}

}  // namespace

int main(int argc, char** argv) {
    pvbench::TubesOptions a;
    if (int rc = 0; !pvbench::commandLine(argc, argv, a, rc)) return rc;
    try {
        std::filesystem::create_directories(a.out);
        pvbench::StreamedObject out;
        out.member("machine", pvbench::machineJson());
        out.member("band_voxels", 0.15);
        out.member("timing", "ray casting only, fastest of " + std::to_string(a.repeat) +
                                 " frames, the configurations interleaved; --before: its own -v frame time, once");
        out.beginArray("views");
        for (const View& v : views(a)) {
            const pv::InputOptions in = inputOf(v);
            auto fs = std::make_shared<const pv::FieldSet>(pv::loadFields(in, false));
            const std::vector<pvbench::RefLine> ref = reference(v, *fs);
            Json row;
            row["view"] = v.name;
            row["command"] = "pvcast render " + flags(v);
            row["reference"] = v.exact.empty() ? "cubic extraction" : "exact lines";
            std::vector<std::vector<std::uint8_t>> pngs;
            if (!a.before.empty()) {
                const std::string png = a.out + "/" + v.name + "-before.png";
                double s = NAN;
                std::string error;
                if (!runBefore(a.before, v, png, s, error)) {
                    row["before"] = "failed: " + error;
                    std::filesystem::remove(png);
                } else {
                    int w = 0, h = 0;
                    std::vector<std::uint8_t> rgba = pv::readPng(png, w, h);
                    std::vector<bool> drawn(std::size_t(w) * h);
                    for (std::size_t i = 0; i < drawn.size(); ++i)
                        drawn[i] = rgba[4 * i] != 0 || rgba[4 * i + 1] != 0 || rgba[4 * i + 2] != 0;
                    const pvk::pv_render_params p = pv::makeRenderParams(frameOf(v, true), *fs);
                    Json b = fidelityJson(pvbench::measureTubes(p, drawn, ref, 0.15 * p.voxel));
                    b["frame_seconds"] = num(s, "%.3f");
                    row["before"] = b;
                    pngs.push_back(std::move(rgba));
                }
            }
            // Both reconstructions on one renderer (the mask is made once), frames interleaved.
            pvbench::Backend be = pvbench::denseBackend("cpu", fs, frameOf(v, true));
            pvbench::warm(be);
            double best[2] = {1e30, 1e30};
            pv::Image img[2];
            for (int r = 0; r < a.repeat; ++r)
                for (int c = 0; c < 2; ++c) {
                    pvbench::Frame f = be.render(frameOf(v, c == 0));
                    best[c] = std::min(best[c], f.stats.seconds);
                    img[c] = std::move(f.image);
                }
            for (int c = 0; c < 2; ++c) {
                const pvk::pv_render_params p = pv::makeRenderParams(frameOf(v, c == 0), *fs);
                std::vector<bool> drawn(img[c].cls.size());
                for (std::size_t i = 0; i < drawn.size(); ++i) drawn[i] = img[c].cls[i] != pvk::PV_CLASS_NONE;
                Json j = fidelityJson(pvbench::measureTubes(p, drawn, ref, 0.15 * p.voxel));
                j["frame_seconds"] = num(best[c], "%.3f");
                row[c == 0 ? "cubic" : "linear"] = j;
                pv::writePng(a.out + "/" + v.name + (c == 0 ? "-cubic.png" : "-linear.png"), v.width, v.height, img[c].rgba);
                pngs.push_back(img[c].rgba);
            }
            sideBySide(a.out + "/" + v.name + "-side-by-side.png", pngs, v.width, v.height);
            out.element(row);
        }
        out.endArray();
        // `pvcast extract NAME --dims N N N --w W --reconstruction cubic|linear`, against DESIGN.md's exact lines.
        out.beginArray("line_accuracy");
        const std::vector<int> stuartDims = a.quick ? std::vector<int>{64} : std::vector<int>{32, 64, 128};
        for (const char* w : {"a", "b"}) {
            for (int n : stuartDims) out.element(lineAccuracy("stuart", n, w));
            out.element(lineAccuracy("moving-center", a.quick ? 32 : 64, w));
            out.element(lineAccuracy("burgers", a.quick ? 32 : 64, w));
        }
        out.endArray();
        out.finish();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pvcast-bench-tubes: %s\n", e.what());
        return 1;
    }
    return 0;
}
