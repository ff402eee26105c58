// Runs generate, convert, info, extract and render over dense inputs or .pvb containers.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "cli/command_line.h"
#include "cli/info.h"
#include "container/pvb_file.h"
#include "container/pvb_series.h"
#include "container/sparse_source.h"
#include "converter/convert.h"
#include "converter/field_io.h"
#include "converter/series_convert.h"
#include "converter/topology.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/extract.h"
#include "core/files.h"
#include "core/generators.h"
#include "core/json.h"
#include "core/line_pieces.h"
#include "core/line_tracks.h"
#include "core/mask.h"
#include "core/progress.h"
#include "core/vtk_write.h"
#include "input/input.h"
#include "input/scene.h"
#include "render/camera_file.h"
#include "render/frame_renderer.h"
#include "render/png_write.h"

namespace pv {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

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

bool isContainer(const Command& c) { return isContainerInput(c.in); }

int runGenerate(const Command& c) {
    if (!findGenerator(c.in.input)) throw Error("unknown data set '" + c.in.input + "'");
    probeWritable(c.output);
    Grid v = generate(c.in.input, c.in.dims, c.in.time);
    std::string ext = std::filesystem::path(c.output).extension().string();
    if (ext == ".nhdr" || ext == ".nrrd") writeNrrd(c.output, v);
    else writeRaw(c.output, v);
    const Dims& d = v.dims();
    say(c, "wrote " + c.in.input + " " + std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" +
               std::to_string(d[2]) + " to " + c.output);
    return 0;
}

// `pvcast convert --series`: one container per snapshot and the index naming them, a line per step.
int runConvertSeries(const Command& c, ConvertOptions o) {
    if (!c.exportNanoVdb.empty()) throw Error("--export-nanovdb writes one field; convert a series' step alone for it");
    if (c.in.timeGiven) throw Error("--time picks a step to show; a series converts all of its steps");
    const SeriesFrames frames = inputFrames(c.in);
    o.provenance = "input: " + c.in.input + "\n";
    say(c, "series: " + std::to_string(frames.paths.size()) + " snapshots, " + frames.axis.rangeText() + ", w = " + o.w.name());
    const SeriesConvertStats st = convertSeries(frames, readerOptions(c.in), c.output, o,
                                                [&](std::size_t k, const ConvertStats& cs, bool reused) {
        const std::string head = "step " + std::to_string(k + 1) + "/" + std::to_string(frames.paths.size()) + " (t = " +
                                 fmt("%g", frames.axis.times()[k]) + "): ";
        if (reused) say(c, head + "kept (converted before from the same snapshots)");
        else
            say(c, head + std::to_string(cs.leaves) + " bricks, " + fmt("%.4f", cs.activeFraction) + " of cells active, " +
                       fmt("%.2f s", cs.totalSeconds) + " (" + fmt("%.0f MB/s", cs.inputBytes / 1e6 / cs.totalSeconds) + ")");
    });
    say(c, "wrote " + std::to_string(st.steps) + " steps (" + std::to_string(st.converted) + " converted, " +
               std::to_string(st.reused) + " kept; " + fmt("%.1f MB", double(st.bytes) / 1e6) + ") in " +
               fmt("%.1f s", st.seconds) + "; index " + c.output);
    return 0;
}

int runConvert(const Command& c) {
    probeWritable(c.output);
    if (!c.exportNanoVdb.empty()) probeWritable(c.exportNanoVdb);
    ConvertOptions o = convertOptions(c.in, c.render.radius);
    if (c.render.minStrength >= 0) o.minStrength = c.render.minStrength;
    o.nanToZero = c.nan == "zero";
    o.zstdLevel = c.zstdLevel;
    o.progress = Progress::wanted(c.quiet);
    if (c.in.series) return runConvertSeries(c, o);
    checkTimeAllowed(c.in);
    const std::string ext = std::filesystem::path(c.output).extension().string();
    if (ext == ".nrrd" || ext == ".nhdr") {
        // A dense snapshot of the input's v, streamed: the form a solver's text output is kept in (a tenth of it).
        auto reader = inputFactory(c.in, c.timeSeries)();
        if (reader->components() != 3)
            throw Error("'" + c.in.input + "' holds " + std::to_string(reader->components()) + " components per node; a velocity field needs 3");
        writeNrrd(c.output, *reader);
        say(c, "wrote the velocity of " + c.in.input + " (" + std::to_string(reader->lattice().nodeCount()) + " nodes" +
                   (std::isnan(reader->time()) ? std::string() : ", t = " + fmt("%g", reader->time())) + ") to " + c.output);
        return 0;
    }
    if (o.w.kind == WChoice::Material)
        throw Error("w = Da needs a time series: convert the snapshots with --series (dv/dt comes from the neighbouring steps)");
    ConvertStats st = convertToPvb(inputFactory(c.in, c.timeSeries), c.output, o);
    if (st.nonFinite) verbose(c, "replaced " + std::to_string(st.nonFinite) + " NaN/Inf values by 0");
    verbose(c, "read " + fmt("%.2f s", st.readSeconds) + ", derive " + fmt("%.2f s", st.deriveSeconds) + ", mask " +
                   fmt("%.2f s", st.maskSeconds) + ", compress " + fmt("%.2f s", st.compressSeconds) + ", total " +
                   fmt("%.2f s", st.totalSeconds) + " (" + fmt("%.0f MB/s", st.inputBytes / 1e6 / st.totalSeconds) + ")");
    if (!c.exportNanoVdb.empty()) {
        PvbFile f(c.output);
        exportNanoVdb(c.exportNanoVdb, f.maskBytes(), f.info().lattice, [&](std::size_t i) {
                          Brick b;
                          f.readBrick(i, b);
                          return b;
                      });
        say(c, "wrote NanoVDB grids v, w, mask, vorticity, swirl to " + c.exportNanoVdb);
    }
    say(c, "wrote " + std::to_string(st.leaves) + " bricks (" + std::to_string(st.activeLeaves) + " with active cells, " +
               fmt("%.4f", st.activeFraction) + " of cells active) to " + c.output);
    return 0;
}

void summarizeLines(const Command& c, const ExtractResult& r) {
    std::size_t cores = 0;
    for (const auto& l : r.lines) {
        std::size_t n = 0;
        for (int k : l.cls) n += k == 1;
        cores += 2 * n > l.cls.size();
    }
    say(c, "wrote " + std::to_string(r.lines.size()) + " lines (" + std::to_string(cores) + " vortex corelines, " +
               std::to_string(r.lines.size() - cores) + " bifurcation lines) to " + c.output);
}

// The lines of one field: a container's (from its bricks), or a dense input's (with its w derived).
ExtractResult extractFrom(const Command& c, const std::string& container, const InputOptions& in) {
    auto t0 = Clock::now();
    FieldSet fs;
    FaceFlags faces;
    DataScales scales;  // only the container's criterion matters here
    if (!container.empty()) {
        PvbFile file(container);
        SparseSource src(file);
        fs = denseFields(src);
        faces = computeFaceFlags(fs);
        restrictToActive(faces, src);
        scales.maskStrength = file.info().minStrength;
    } else {
        fs = loadFields(in, c.timeSeries);
        faces = computeFaceFlags(fs);
    }
    keepStrongFaces(faces, fs, strengthRate(minStrengthOf(c.render, scales), fs.vScale, fs.v.lattice));
    verbose(c, "fields and face flags: " + fmt("%.3f s", since(t0)));
    auto t2 = Clock::now();
    ExtractOptions eo;
    eo.tolerance = c.tolerance;
    ExtractResult r = extractLines(fs, faces, eo);
    keepSwirling(r.lines, c.render.minSwirl);
    verbose(c, "extract: " + fmt("%.3f s", since(t2)) + ", " + std::to_string(r.facesKept) + " of " +
                   std::to_string(r.facesTested) + " faces kept, " + std::to_string(r.facePoints) + " face points");
    return r;
}

// `extract --all-times`: a .vtk per step, tracked from step to step, and the .vtk.series ParaView opens as one
// time-varying data set. Only the step before stays in memory.
int runExtractAllTimes(const Command& c) {
    if (c.in.timeGiven) throw Error("--all-times extracts every step; --time picks one");
    std::unique_ptr<PvbSeries> series;
    SeriesFrames frames;
    TimeAxis axis;
    Lattice L;
    if (c.in.series) {
        frames = inputFrames(c.in);
        axis = frames.axis;
        L = frames.lattice;
    } else {
        series = std::make_unique<PvbSeries>(c.in.input);
        axis = series->axis();
        L = series->lattice();
    }
    const std::filesystem::path out(c.output);
    if (out.extension() != ".vtk") throw Error("--all-times writes legacy VTK: -o must end in .vtk, got '" + c.output + "'");
    const std::string seriesPath = c.output + ".series";
    probeWritable(seriesPath);
    Json files = Json::array();
    std::vector<PolyLine> prev;
    long long nextId = 0;
    std::size_t lines = 0;
    for (std::size_t k = 0; k < axis.size(); ++k) {
        InputOptions in = c.in;
        in.time = axis.times()[k];
        in.timeGiven = true;
        ExtractResult r = extractFrom(c, series ? series->stepPath(k) : std::string(), in);
        assignTracks(prev, r.lines, L, nextId);
        char name[32];
        std::snprintf(name, sizeof name, "-%05zu.vtk", k);
        const std::string file = out.stem().string() + name;
        writeVtkLines((out.parent_path() / file).string(), r);
        files.push_back(Json{{"name", file}, {"time", axis.times()[k]}});
        std::set<long long> before;
        for (const PolyLine& p : prev) before.insert(p.track);
        std::size_t continued = 0;
        for (const PolyLine& l : r.lines) continued += before.count(l.track);
        lines += r.lines.size();
        say(c, "step " + std::to_string(k + 1) + "/" + std::to_string(axis.size()) + " (t = " + fmt("%g", axis.times()[k]) +
                   "): " + std::to_string(r.lines.size()) + " lines, " + std::to_string(continued) +
                   " continuing a line of the step before, to " + file);
        prev = std::move(r.lines);
    }
    Json j;
    j["file-series-version"] = "1.0";
    j["files"] = files;
    writeFileAtomically(seriesPath, j.dump(1) + "\n");
    say(c, "wrote " + std::to_string(lines) + " lines in " + std::to_string(nextId) + " tracks over " +
               std::to_string(axis.size()) + " steps; " + seriesPath + " opens them in ParaView");
    return 0;
}

int runExtract(const Command& c) {
    if (c.allTimes) {
        if (!isSeriesInput(c.in)) {
            if (!findGenerator(c.in.input)) InputFd exists(c.in.input);  // a missing file says so
            throw Error("--all-times extracts every step of a time series; '" + c.in.input + "' is a single field");
        }
        return runExtractAllTimes(c);
    }
    probeWritable(c.output);
    checkTimeAllowed(c.in);
    std::string container;
    if (isContainer(c)) container = c.in.input;
    else if (!c.in.series && isSeriesInput(c.in)) {
        PvbSeries series(c.in.input);
        container = series.stepPath(selectedStep(c.in, series.axis()));
    }
    ExtractResult r = extractFrom(c, container, c.in);
    writeVtkLines(c.output, r);
    summarizeLines(c, r);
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
