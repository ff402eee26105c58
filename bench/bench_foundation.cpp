// Foundation benchmark: mask, extraction and CPU render (filter on vs off) per data set, as JSON on stdout.
#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <cstring>
#include <string>
#include <vector>

#include "bench_common.h"
#include "core/dense_source.h"
#include "container/extract_lines.h"
#include "core/generators.h"
#include "core/mask.h"
#include "machine_info.h"
#include "render/render_options.h"

namespace {

pvbench::Timing timing(const pvbench::FoundationOptions& a) { return pvbench::Timing{a.repeat, 1e30, 1.0}; }

// The mask alone, stage by stage (each a median of --repeat): the face flags, the cells and dilation on given
// flags, the dilation of the raw cells alone, and the whole mask with and without the renderer's strength
// criterion (the table1 "filter" figure is the latter), and the very first mask once. Fields are derived before
// any clock starts.
pvbench::Json maskStages(const std::string& name, const pv::FieldSet& fs, double radius, float minRate,
                         const pvbench::FoundationOptions& a) {
    using pvbench::num;
    // The process's first mask of this size finds no warm scratch (core/thread_scratch.h): run one data set per
    // process for a cold figure.
    const double firstS = pvbench::medianSeconds(1, [&] { (void)pv::computeMask(fs, radius, minRate); });
    pv::FaceFlags ff;
    const double flagsS = pvbench::medianSeconds(a.repeat, [&] { ff = pv::computeFaceFlags(fs); });
    pv::PvMask m0, m1;
    const double cellsS = pvbench::medianSeconds(a.repeat, [&] { m0 = pv::computeMask(fs, ff, radius); });
    const double cellsStrongS = pvbench::medianSeconds(a.repeat, [&] { m1 = pv::computeMask(fs, ff, radius, minRate); });
    std::vector<std::uint8_t> cells;
    const double dilateS = pvbench::medianSeconds(a.repeat, [&] {
        cells = m0.active;
        pv::dilateBox(cells, m0.cells, m0.dilation);
    });
    const double wholeS = pvbench::medianSeconds(a.repeat, [&] { m0 = pv::computeMask(fs, radius); });
    const double wholeStrongS = pvbench::medianSeconds(a.repeat, [&] { m1 = pv::computeMask(fs, radius, minRate); });
    pvbench::Json r;
    r["dataset"] = name;
    r["dims"] = {a.dims, a.dims, a.dims};
    r["min_rate"] = num(minRate, "%.4g");
    r["dilation"] = {m0.dilation[0], m0.dilation[1], m0.dilation[2]};
    r["face_flags_seconds"] = num(flagsS, "%.4f");
    r["cells_and_dilation_seconds"] = num(cellsS, "%.4f");
    r["cells_strength_and_dilation_seconds"] = num(cellsStrongS, "%.4f");
    r["dilation_seconds"] = num(dilateS, "%.4f");
    r["mask_seconds"] = num(wholeS, "%.4f");
    r["mask_strength_seconds"] = num(wholeStrongS, "%.4f");
    r["mask_strength_first_seconds"] = num(firstS, "%.4f");
    r["active_fraction"] = num(m0.activeFraction, "%.5f");
    r["active_fraction_strength"] = num(m1.activeFraction, "%.5f");
    return r;
}

pvbench::Json benchOne(const std::string& name, const pvbench::FoundationOptions& a) {
    pv::FieldSet fs = pv::deriveFields(pv::generate(name, {a.dims, a.dims, a.dims}), pv::WChoice::parse("a"));
    pv::RenderOptions o;
    o.width = o.height = a.size;
    double radius = pv::tubeRadius(o, fs.v.lattice);
    if (a.maskOnly) return maskStages(name, fs, radius, pv::makeRenderParams(o, fs).newton.min_rate, a);
    pv::PvMask mask;
    double maskS = pvbench::medianSeconds(a.repeat, [&] { mask = pv::computeMask(fs, radius); });
    pv::ExtractResult lines;
    pv::LineOptions lo;
    lo.minStrength = 0;  // every line, as the mask below keeps every cell
    double extractS = pvbench::medianSeconds(a.repeat, [&] { lines = pv::extractFieldLines(fs, lo); });
    // Side by side in one run, interleaved, so machine noise hits both alike; each one's fastest frame (ray
    // casting only: the renderer's own mask is computed before the first frame's clock starts).
    pvbench::Backend b = pvbench::denseBackend("cpu-dense", pvbench::borrowed(fs), o);
    const std::vector<pvbench::Config> cs = pvbench::timeSkips(b, b.base, {pvk::PV_SKIP_HDDA, pvk::PV_SKIP_NONE}, timing(a));
    const pv::RenderStats &on = cs[0].last.stats, &off = cs[1].last.stats;
    double sOn = cs[0].best(), sOff = cs[1].best();
    using pvbench::num;
    pvbench::Json r;
    r["dataset"] = name;
    r["dims"] = {a.dims, a.dims, a.dims};
    r["mask_seconds"] = num(maskS, "%.4f");
    r["active_fraction"] = num(mask.activeFraction, "%.5f");
    r["raw_fraction"] = num(mask.rawFraction, "%.5f");
    r["extract_seconds"] = num(extractS, "%.4f");
    r["lines"] = lines.lines.size();
    r["render_size"] = {a.size, a.size};
    r["render_filter_on_seconds"] = num(sOn, "%.4f");
    r["render_filter_off_seconds"] = num(sOff, "%.4f");
    r["filter_speedup"] = num(sOff / sOn, "%.2f");
    r["seeds_on"] = on.seeds;
    r["hits_on"] = on.hits;
    r["seeds_off"] = off.seeds;
    r["samples"] = on.samples;
    return r;
}

}  // namespace

int main(int argc, char** argv) {
    pvbench::FoundationOptions a;
    if (int rc = 0; !pvbench::commandLine(argc, argv, a, rc)) return rc;
    if (a.all) {
        a.datasets.clear();
        for (const auto& g : pv::generators()) a.datasets.push_back(g.name);
    }
    try {
        pvbench::StreamedObject out;
        out.member("benchmark", "foundation");
        out.member("machine", pvbench::machineJson());
        out.member("repeat", a.repeat);
        out.member("timing", timing(a).describe());
        out.member("w", "a");
        out.member("newton_iterations", 10);
        out.member("step_voxels", 0.5);
        out.beginArray("results");
        for (const auto& name : a.datasets) out.element(benchOne(name, a));
        out.endArray();
        out.finish();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pvcast-bench-foundation: error: %s\n", e.what());
        return 1;
    }
}
