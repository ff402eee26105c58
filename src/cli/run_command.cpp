// Runs generate, convert, info, extract and render over dense inputs or .pvb containers.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "cli/command_line.h"
#include "cli/info.h"
#include "container/pvb_file.h"
#include "container/pvb_series.h"
#include "converter/convert.h"
#include "converter/field_io.h"
#include "converter/series_convert.h"
#include "converter/topology.h"
#include "core/atomic_file.h"
#include "core/clock.h"
#include "core/error.h"
#include "core/files.h"
#include "core/generators.h"
#include "core/json.h"
#include "core/line_stats.h"
#include "core/output_formats.h"
#include "core/printable.h"
#include "core/progress.h"
#include "core/vtk_write.h"
#include "input/convert_input.h"
#include "input/extract_input.h"
#include "input/input.h"
#include "input/pair_source.h"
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

// `pvcast convert --series`: one container per snapshot and the index naming them, a line per step.
int runConvertSeries(const Command& c, ConvertOptions o) {
    if (!c.exportNanoVdb.empty()) throw Error("--export-nanovdb writes one field; convert a series' step alone for it");
    if (c.in.timeGiven) throw Error("--time picks a step to show; a series converts all of its steps");
    if (outputFormat("convert", c.output) != OutputFormat::Pvb) throw Error("-o: a series converts into a .pvb index");
    const SeriesFrames frames = inputFrames(c.in);
    o.provenance = "input: " + c.in.input + "\n";
    say(c, "series: " + std::to_string(frames.paths.size()) + " snapshots, " + frames.axis.rangeText() + ", w = " +
                   (o.stepPair ? o.stepPairName : o.w.name()));
    const SeriesConvertStats st = convertSeries(frames, readerOptions(c.in), c.output, o,
                                                [&](std::size_t k, const ConvertStats& cs, bool reused) {
        const std::string head = "step " + std::to_string(k + 1) + "/" + std::to_string(frames.paths.size()) + " (t = " +
                                 formatted("%g", frames.axis.times()[k]) + "): ";
        if (reused) say(c, head + "kept (converted before from the same snapshots)");
        else
            say(c, head + std::to_string(cs.leaves) + " bricks, " + formatted("%.4f", cs.activeFraction) + " of cells active, " +
                       formatted("%.2f s", cs.totalSeconds) + " (" + formatted("%.0f MB/s", cs.inputBytes / 1e6 / cs.totalSeconds) + ")");
    });
    say(c, "wrote " + std::to_string(st.steps) + " steps (" + std::to_string(st.converted) + " converted, " +
               std::to_string(st.reused) + " kept; " + formatted("%.1f MB", double(st.bytes) / 1e6) + ") in " +
               formatted("%.1f s", st.seconds) + "; index " + c.output);
    return 0;
}

int runConvert(const Command& c) {
    probeWritable(c.output);
    if (!c.exportNanoVdb.empty()) probeWritable(c.exportNanoVdb);
    ConvertParams p = convertParams(c);
    p.progress = Progress::wanted(c.quiet);
    const ConvertSource src = convertSource(c.in, c.timeSeries, p);
    const ConvertOptions& o = src.options;
    if (c.in.series) return runConvertSeries(c, o);
    checkTimeAllowed(c.in);
    if (outputFormat("convert", c.output) != OutputFormat::Pvb) {
        if (transformsPair(c.in))
            throw Error("-o: --observer and --w liutex make a pair of their own, which only a .pvb container keeps");
        const double t = writeVelocitySnapshot(inputFactory(c.in, c.timeSeries), c.in.input, c.output);
        say(c, "wrote the velocity of " + c.in.input + (std::isnan(t) ? std::string() : " (t = " + formatted("%g", t) + ")") +
                   " to " + c.output);
        return 0;
    }
    ConvertStats st = convertToPvb(src.openV, c.output, o);
    if (st.nonFinite) verbose(c, "replaced " + std::to_string(st.nonFinite) + " NaN/Inf values by 0");
    verbose(c, "read " + formatted("%.2f s", st.readSeconds) + ", derive " + formatted("%.2f s", st.deriveSeconds) + ", mask " +
                   formatted("%.2f s", st.maskSeconds) + ", compress " + formatted("%.2f s", st.compressSeconds) + ", total " +
                   formatted("%.2f s", st.totalSeconds) + " (" + formatted("%.0f MB/s", st.inputBytes / 1e6 / st.totalSeconds) + ")");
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
               formatted("%.4f", st.activeFraction) + " of cells active) to " + c.output);
    return 0;
}

// `extract --all-times`: a line file per step (NAME-NNNNN.vtk or .vtp), tracked from step to step, and the
// NAME.vtk.series ParaView opens as one time-varying data set; extractAllTimes keeps only the step before.
int runExtractAllTimes(const Command& c, const LineOptions& o) {
    const std::filesystem::path out(c.output);
    outputFormat("extract", c.output);
    const std::string seriesPath = c.output + ".series";
    probeWritable(seriesPath);
    Json files = Json::array();
    std::size_t lines = 0, steps = 0;
    long long tracks = 0;
    extractAllTimes(c.in, o, [&](std::size_t k, double t, ExtractResult& r, std::size_t continued) {
        for (const std::string& n : r.notes)
            if (!c.quiet && k == 0) std::fprintf(stderr, "pvcast: note: %s\n", n.c_str());
        char name[32];
        std::snprintf(name, sizeof name, "-%05zu", k);
        const std::string file = out.stem().string() + name + out.extension().string();
        writeLines((out.parent_path() / file).string(), r);
        files.push_back(Json{{"name", file}, {"time", t}});
        lines += r.lines.size();
        for (const PolyLine& l : r.lines) tracks = std::max(tracks, l.track + 1);
        ++steps;
        say(c, "step " + std::to_string(k + 1) + " (t = " + formatted("%g", t) + "): " + lineSummary(r.lines) + ", " +
                   std::to_string(continued) + " continuing a line of the step before, to " + file);
    });
    Json j;
    j["file-series-version"] = "1.0";
    j["files"] = files;
    writeFileAtomically(seriesPath, j.dump(1) + "\n");
    say(c, "wrote " + std::to_string(lines) + " lines in " + std::to_string(tracks) + " tracks over " +
               std::to_string(steps) + " steps; " + seriesPath + " opens them in ParaView");
    return 0;
}

int runExtract(const Command& c) {
    const LineOptions o = lineOptions(c);
    if (c.allTimes) return runExtractAllTimes(c, o);
    probeWritable(c.output);
    auto t0 = Clock::now();
    ExtractResult r = extractInput(c.in, c.timeSeries, o);
    for (const std::string& n : r.notes)
        if (!c.quiet) std::fprintf(stderr, "pvcast: note: %s\n", n.c_str());
    verbose(c, "extract: " + formatted("%.3f s", since(t0)) + ", " + std::to_string(r.facesKept) + " of " +
                   std::to_string(r.facesTested) + " faces kept, " + std::to_string(r.facePoints) + " face points");
    writeLines(c.output, r);
    say(c, "wrote " + lineSummary(r.lines) + " to " + c.output);
    return 0;
}

void reportFrame(const Command& c, const FrameStats& st) {
    const std::string backend = st.backend == "cpu" ? "cpu, " + std::to_string(st.threads) + " threads" : st.backend;
    verbose(c, "render (" + backend + "): " + formatted("%.3f s", st.work.seconds) + ", " + std::to_string(st.work.samples) +
                   " samples, " + std::to_string(st.work.seeds) + " Newton seeds, " + std::to_string(st.work.hits) + " tube hits");
    const PagingStats& ps = st.paging;
    if (!ps.paged) return;
    verbose(c, "paging: " + std::to_string(ps.passes) + " passes, " + std::to_string(ps.requested) + " bricks requested, " +
                   std::to_string(ps.loaded) + " loaded (" + std::to_string(ps.distinct) + " distinct, reload factor " +
                   formatted("%.3f", ps.reloadFactor()) + ", " + std::to_string(ps.cacheHits) + " from the host cache)");
    verbose(c, "paging: " + formatted("%.1f MiB", double(ps.bytesDecoded) / (1 << 20)) + " decoded, " +
                   formatted("%.1f MiB", double(ps.bytesUploaded) / (1 << 20)) + " uploaded; decode " +
                   formatted("%.3f s", ps.decodeSeconds) + ", upload " + formatted("%.3f s", ps.uploadSeconds) + ", dispatch " +
                   formatted("%.3f s", ps.dispatchSeconds));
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
