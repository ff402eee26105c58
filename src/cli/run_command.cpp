// Runs generate, extract and render: loads the input, derives w, builds the mask and writes the output.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "cli/command_line.h"
#include "core/atomic_file.h"
#include "core/dense_source.h"
#include "core/error.h"
#include "core/extract.h"
#include "core/field_io.h"
#include "core/generators.h"
#include "core/mask.h"
#include "core/progress.h"
#include "core/png_write.h"
#include "core/vtk_write.h"
#include "render/cpu_renderer.h"

namespace pv {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

RawOptions rawOptions(const InputOptions& in) {
    RawOptions ro;
    ro.dims = in.dims;
    ro.haveDims = in.dims[0] > 0;
    ro.spacing = in.spacing;
    ro.origin = in.origin;
    return ro;
}

Grid loadVelocity(const InputOptions& in) {
    if (findGenerator(in.input)) return generate(in.input, in.dims, in.time);
    if (!std::filesystem::exists(in.input) && in.input.find('.') == std::string::npos &&
        in.input.find('/') == std::string::npos)
        throw Error("'" + in.input + "' is neither a data set name nor an existing file");
    Grid v = readField(in.input, rawOptions(in));
    if (v.components != 3) throw Error("'" + in.input + "' holds " + std::to_string(v.components) +
                                       " components per node; a velocity field needs 3");
    return v;
}

FieldSet loadFields(const InputOptions& in) {
    Grid v = loadVelocity(in);
    WChoice w = WChoice::parse(in.w);
    if (w.kind != WChoice::File) return deriveFields(std::move(v), w);
    RawOptions ro = rawOptions(in);
    ro.dims = v.lattice.dims;
    ro.haveDims = true;
    ro.origin = v.lattice.origin;
    ro.spacing = v.lattice.spacing;
    Grid user = readField(w.path, ro);
    return deriveFields(std::move(v), w, &user);
}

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
    std::string ext = std::filesystem::path(c.output).extension().string();
    if (ext == ".nhdr" || ext == ".nrrd") writeNrrd(c.output, v);
    else writeRaw(c.output, v);
    const Dims& d = v.dims();
    say(c, "wrote " + c.in.input + " " + std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" +
               std::to_string(d[2]) + " to " + c.output);
    return 0;
}

int runExtract(const Command& c) {
    probeWritable(c.output);
    auto t0 = Clock::now();
    FieldSet fs = loadFields(c.in);
    verbose(c, "fields: " + fmt("%.3f s", since(t0)));
    auto t1 = Clock::now();
    FaceFlags faces = computeFaceFlags(fs);
    PvMask mask = computeMask(fs, faces, c.render.radius);
    verbose(c, "mask: " + fmt("%.3f s", since(t1)) + ", active fraction " + fmt("%.4f", mask.rawFraction));
    auto t2 = Clock::now();
    ExtractOptions eo;
    eo.tolerance = c.tolerance;
    ExtractResult r = extractLines(fs, faces, eo);
    verbose(c, "extract: " + fmt("%.3f s", since(t2)) + ", " + std::to_string(r.facesKept) + " of " +
                   std::to_string(r.facesTested) + " faces kept, " + std::to_string(r.facePoints) + " face points");
    writeVtkLines(c.output, r);
    std::size_t cores = 0;
    for (const auto& l : r.lines) {
        std::size_t n = 0;
        for (int k : l.cls) n += k == 1;
        cores += 2 * n > l.cls.size();
    }
    say(c, "wrote " + std::to_string(r.lines.size()) + " lines (" + std::to_string(cores) + " vortex corelines, " +
               std::to_string(r.lines.size() - cores) + " bifurcation lines) to " + c.output);
    return 0;
}

int runRender(const Command& c) {
    probeWritable(c.output);
    auto t0 = Clock::now();
    FieldSet fs = loadFields(c.in);
    verbose(c, "fields: " + fmt("%.3f s", since(t0)));
    pvk::pv_render_params p = makeRenderParams(c.render, fs);
    auto t1 = Clock::now();
    PvMask mask = computeMask(fs, tubeRadius(c.render, fs.v.lattice));
    verbose(c, "mask: " + fmt("%.3f s", since(t1)) + ", active fraction " + fmt("%.4f", mask.activeFraction) +
                   " (before dilation " + fmt("%.4f", mask.rawFraction) + ")");
    DenseSource src(fs, &mask);
    RenderStats st;
    Image img = renderCpu(src, src.grid(), p, &st, Progress::wanted(c.quiet));
    verbose(c, "render: " + fmt("%.3f s", st.seconds) + ", " + std::to_string(st.samples) + " samples, " +
                   std::to_string(st.seeds) + " Newton seeds, " + std::to_string(st.hits) + " tube hits");
    writePng(c.output, img.width, img.height, img.rgba);
    say(c, "wrote " + std::to_string(img.width) + "x" + std::to_string(img.height) + " image to " + c.output);
    return 0;
}

}  // namespace

int runCommand(const Command& c) {
    switch (c.kind) {
        case Command::Generate: return runGenerate(c);
        case Command::Extract: return runExtract(c);
        case Command::Render: return runRender(c);
        default: throw Error("no command given");
    }
}

}  // namespace pv
