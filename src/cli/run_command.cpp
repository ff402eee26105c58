// Runs generate, convert, info, extract and render over dense inputs or .pvb containers.
#include <cstdio>

#include "cli/command_line.h"
#include "cli/info.h"
#include "container/pvb_file.h"
#include "converter/convert.h"
#include "converter/field_io.h"
#include "converter/topology.h"
#include "core/atomic_file.h"
#include "core/clock.h"
#include "core/error.h"
#include "core/generators.h"
#include "core/json.h"
#include "core/line_stats.h"
#include "core/output_formats.h"
#include "core/progress.h"
#include "core/vtk_write.h"
#include "input/convert_input.h"
#include "input/extract_input.h"
#include "input/input.h"
#include "input/scene.h"
#include "render/camera_file.h"
#include "render/frame_renderer.h"
#include "render/png_write.h"

namespace pv {

namespace {

// Fails early, before any long computation, when the output cannot be written; leaves nothing behind.
void probeWritable(const std::string& path) { AtomicFile probe(path); }

void say(const Command& c, const std::string& line) {
    if (!c.quiet) std::printf("%s\n", line.c_str());
}

void verbose(const Command& c, const std::string& line) {
    if (c.verbose && !c.quiet) std::fprintf(stderr, "%s\n", line.c_str());
}

std::string fmt(const char* f, double x) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, x);
    return buf;
}

int runGenerate(const Command& c) {
    if (!findGenerator(c.in.input)) throw Error("unknown data set '" + c.in.input + "'");
    probeWritable(c.output);
    Grid v = generate(c.in.input, c.in.dims, c.in.time);
    switch (outputFormat("generate", c.output)) {
        case OutputFormat::NrrdAttached:
        case OutputFormat::NrrdDetached: writeNrrd(c.output, v); break;
        case OutputFormat::VtkImageData: writeVti(c.output, v); break;
        default: writeRaw(c.output, v);
    }
    const Dims& d = v.dims();
    say(c, "wrote " + c.in.input + " " + std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" +
               std::to_string(d[2]) + " to " + c.output);
    return 0;
}

int runConvert(const Command& c) {
    probeWritable(c.output);
    if (!c.exportNanoVdb.empty()) probeWritable(c.exportNanoVdb);
    ConvertParams p = convertParams(c);
    p.progress = Progress::wanted(c.quiet);
    const ConvertOptions o = convertOptions(c.in, p);
    ConvertStats st = convertToPvb(inputFactory(c.in, c.timeSeries), c.output, o);
    if (st.nonFinite) verbose(c, "replaced " + std::to_string(st.nonFinite) + " NaN/Inf values by 0");
    verbose(c, "read " + fmt("%.2f s", st.readSeconds) + ", derive " + fmt("%.2f s", st.deriveSeconds) + ", mask " +
                   fmt("%.2f s", st.maskSeconds) + ", compress " + fmt("%.2f s", st.compressSeconds) + ", total " +
                   fmt("%.2f s", st.totalSeconds) + " (" + fmt("%.0f MB/s", st.inputBytes / 1e6 / st.totalSeconds) + ")");
    if (!c.exportNanoVdb.empty()) {
        PvbFile f(c.output);
        exportNanoVdb(
            c.exportNanoVdb, f.maskBytes(), f.info().lattice,
            [&](std::size_t i) {
                Brick b;
                f.readBrick(i, b);
                return b;
            },
            f.info().vUnit, f.info().wUnit);
        say(c, "wrote NanoVDB grids v, w, mask, vorticity, swirl to " + c.exportNanoVdb);
    }
    say(c, "wrote " + std::to_string(st.leaves) + " bricks (" + std::to_string(st.activeLeaves) + " with active cells, " +
               fmt("%.4f", st.activeFraction) + " of cells active) to " + c.output);
    return 0;
}

int runExtract(const Command& c) {
    probeWritable(c.output);
    auto t0 = Clock::now();
    ExtractResult r = extractInput(c.in, c.timeSeries, lineOptions(c));
    for (const std::string& n : r.notes)
        if (!c.quiet) std::fprintf(stderr, "pvcast: note: %s\n", n.c_str());
    verbose(c, "extract: " + fmt("%.3f s", since(t0)) + ", " + std::to_string(r.facesKept) + " of " +
                   std::to_string(r.facesTested) + " faces kept, " + std::to_string(r.facePoints) + " face points");
    writeLines(c.output, r);
    say(c, "wrote " + lineSummary(r.lines) + " to " + c.output);
    return 0;
}

void reportFrame(const Command& c, const FrameStats& st) {
    const std::string backend = st.backend == "cpu" ? "cpu, " + std::to_string(st.threads) + " threads" : st.backend;
    verbose(c, "render (" + backend + "): " + fmt("%.3f s", st.work.seconds) + ", " + std::to_string(st.work.samples) +
                   " samples, " + std::to_string(st.work.seeds) + " Newton seeds, " + std::to_string(st.work.hits) + " tube hits");
    const PagingStats& ps = st.paging;
    if (!ps.paged) return;
    verbose(c, "paging: " + std::to_string(ps.passes) + " passes, " + std::to_string(ps.requested) + " bricks requested, " +
                   std::to_string(ps.loaded) + " loaded (" + std::to_string(ps.distinct) + " distinct, reload factor " +
                   fmt("%.3f", ps.reloadFactor()) + ", " + std::to_string(ps.cacheHits) + " from the host cache)");
    verbose(c, "paging: " + fmt("%.1f MiB", double(ps.bytesDecoded) / (1 << 20)) + " decoded, " +
                   fmt("%.1f MiB", double(ps.bytesUploaded) / (1 << 20)) + " uploaded; decode " +
                   fmt("%.3f s", ps.decodeSeconds) + ", upload " + fmt("%.3f s", ps.uploadSeconds) + ", dispatch " +
                   fmt("%.3f s", ps.dispatchSeconds));
}

// What --stats-json gets: the frame's work counters, the memory plan and the paging figures.
void writeStatsJson(const Command& c, const Image& img, const FrameStats& st) {
    if (c.statsJson.empty()) return;
    Json j;
    j["backend"] = st.backend;
    j["width"] = img.width;
    j["height"] = img.height;
    j["seconds"] = jsonNumber(st.work.seconds, "%.6f");
    j["samples"] = st.work.samples;
    j["seeds"] = st.work.seeds;
    j["hits"] = st.work.hits;
    j["budget_bytes"] = st.plan.budget;
    j["overhead_bytes"] = st.plan.overhead;
    j["device"] = st.device;
    j["driver"] = st.driver;
    j["paging"] = st.paging.json();
    writeFileAtomically(c.statsJson, jsonText(j) + "\n");
}

}  // namespace

RendererOptions terminalRendererOptions(const Command& c) {
    RendererOptions o = rendererOptions(c);
    o.progress = Progress::wanted(c.quiet);
    if (c.verbose && !c.quiet) o.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    if (!c.quiet) o.note = [](const std::string& line) { std::fprintf(stderr, "pvcast: note: %s\n", line.c_str()); };
    return o;
}

namespace {

int runRender(const Command& c) {
    if (c.listDevices) {
        for (const std::string& d : listVulkanDevices()) std::printf("%s\n", d.c_str());
        return 0;
    }
    probeWritable(c.output);
    if (!c.statsJson.empty()) probeWritable(c.statsJson);
    const RenderOptions frame = frameOptions(c);
    FrameRenderer renderer(openScene(c.in, c.timeSeries, false), terminalRendererOptions(c));
    Frame f = renderer.render(frame);
    reportFrame(c, f.stats);
    writeStatsJson(c, f.image, f.stats);
    writePng(c.output, f.image.width, f.image.height, f.image.rgba);
    say(c, "wrote " + std::to_string(f.image.width) + "x" + std::to_string(f.image.height) + " image to " + c.output);
    return 0;
}

}  // namespace

int runCommand(const Command& c) {
    switch (c.kind) {
        case Command::Generate: return runGenerate(c);
        case Command::Convert: return runConvert(c);
        case Command::Info: return runInfo(c);
        case Command::Extract: return runExtract(c);
        case Command::Render: return runRender(c);
        case Command::View: return runView(c);
        default: throw Error("no command given");
    }
}

}  // namespace pv
