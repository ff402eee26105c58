// Gathers the facts `pvcast info` prints as key/value pairs, then formats them as text or JSON.
#include "cli/info.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <utility>
#include <vector>

#include "input/input.h"
#include "core/error.h"
#include "core/generators.h"
#include "core/json.h"
#include "container/pvb_file.h"
#include "container/pvb_series.h"
#include "render/render_options.h"

namespace pv {

namespace {

// One fact: its JSON value, which the text form prints too (strings bare, numbers as %.10g).
struct Fact {
    std::string key;
    Json value;
};

Json num(double x) { return jsonNumber(x, "%.10g"); }

Json triple(const double* a) { return Json::array({num(a[0]), num(a[1]), num(a[2])}); }

void latticeFacts(std::vector<Fact>& f, const Lattice& L) {
    Vec3d hi = L.upper();
    f.push_back({"dims", Json::array({L.dims[0], L.dims[1], L.dims[2]})});
    f.push_back({"bbox_min", triple(L.origin.data())});
    f.push_back({"bbox_max", triple(hi.data())});
    f.push_back({"spacing", triple(L.spacing.data())});
}

std::vector<Fact> containerFacts(const std::string& path) {
    PvbFile file(path);
    const PvbHeader& h = file.header();
    std::vector<Fact> f;
    f.push_back({"kind", "pvb container version " + std::to_string(h.version)});
    latticeFacts(f, file.info().lattice);
    const auto& tree = file.mask().tree();
    f.push_back({"leaves", tree.nodeCount(0)});
    f.push_back({"lower_nodes", tree.nodeCount(1)});
    f.push_back({"upper_nodes", tree.nodeCount(2)});
    double cells = double(h.dims[0] - 1) * (h.dims[1] - 1) * (h.dims[2] - 1);
    f.push_back({"active_cells", h.activeVoxels});
    f.push_back({"active_fraction", num(double(h.activeVoxels) / cells)});
    f.push_back({"mask_bytes", h.maskSize});
    double comp = double(file.compressedBytes()), raw = double(h.rawBrickBytes);
    f.push_back({"compressed_brick_bytes", file.compressedBytes()});
    f.push_back({"raw_brick_bytes", h.rawBrickBytes});
    f.push_back({"compression_ratio", num(comp > 0 ? raw / comp : 0)});
    f.push_back({"file_bytes", file.fileBytes()});
    f.push_back({"radius", num(h.radius)});
    f.push_back({"f_scale", num(h.fScale)});
    f.push_back({"v_scale", num(h.vScale * h.vUnit)});  // rms|v| in the input's units
    f.push_back({"v_unit", num(h.vUnit)});  // the bricks hold v / v_unit and w / w_unit
    f.push_back({"w_unit", num(h.wUnit)});
    f.push_back({"min_strength", num(h.minStrength)});
    // Vorticity in the input's units (the bricks hold it divided by v_unit).
    f.push_back({"vorticity_max", num(h.contextMax * h.vUnit)});
    f.push_back({"context_range", Json::array({num(0), num(h.contextHigh * h.vUnit)})});
    f.push_back({"dvr_opacity", num(contextOpacity(RenderOptions{}, file.info().lattice, dataScales(file.info())))});
    std::istringstream prov(file.info().provenance);
    std::string line;
    while (std::getline(prov, line)) {
        auto colon = line.find(": ");
        if (colon != std::string::npos) f.push_back({"provenance_" + line.substr(0, colon), line.substr(colon + 2)});
    }
    return f;
}

Json timesOf(const TimeAxis& axis) {
    Json t = Json::array();
    for (double x : axis.times()) t.push_back(num(x));
    return t;
}

// A series container: its steps and their files, then the facts of the step --time selects (the first by default),
// so `provenance_w` and the like describe what a render of the series shows.
std::vector<Fact> seriesFacts(const Command& c) {
    PvbSeries series(c.in.input);
    std::vector<Fact> f;
    f.push_back({"kind", "pvb series version " + std::to_string(kSeriesVersion) + " (" + std::to_string(series.size()) +
                             " step containers)"});
    f.push_back({"steps", series.size()});
    f.push_back({"times", timesOf(series.axis())});
    std::uint64_t total = 0;
    Json bytes = Json::array();
    for (std::size_t k = 0; k < series.size(); ++k) {
        const std::uint64_t b = std::filesystem::file_size(series.stepPath(k));
        bytes.push_back(b);
        total += b;
    }
    f.push_back({"step_file_bytes", bytes});
    f.push_back({"series_bytes", total});
    const std::size_t k = selectedStep(c.in, series.axis());
    f.push_back({"step", k});
    f.push_back({"step_time", num(series.axis().times()[k])});
    f.push_back({"step_file", series.stepPath(k)});
    for (Fact& g : containerFacts(series.stepPath(k)))
        if (g.key != "kind") f.push_back(std::move(g));
    return f;
}

std::vector<Fact> inputFacts(const Command& c) {
    auto reader = inputFactory(c.in, c.timeSeries)();
    std::vector<Fact> f;
    if (c.in.series) {
        const SeriesFrames frames = inputFrames(c.in);
        f.push_back({"kind", "3D series of " + std::to_string(frames.paths.size()) + " snapshots"});
        f.push_back({"steps", frames.paths.size()});
        f.push_back({"times", timesOf(frames.axis)});
        const std::size_t k = selectedStep(c.in, frames.axis);
        f.push_back({"step", k});
        f.push_back({"step_file", frames.paths[k]});
        f.push_back({"step_kind", reader->description()});
    } else {
        f.push_back({"kind", reader->description()});
    }
    latticeFacts(f, reader->lattice());
    f.push_back({"components", reader->components()});
    f.push_back({"float32_bytes", std::uint64_t(reader->lattice().nodeCount()) * std::uint64_t(reader->components()) * 4});
    reader.reset();
    // The derived fields' scales: what render's defaults follow (the context range, the strength criterion's unit).
    try {
        const FieldSet fs = loadFields(c.in, c.timeSeries);
        std::uint64_t solid = 0;
        for (std::size_t q = 0; q < fs.v.lattice.nodeCount(); ++q) solid += !std::isfinite(fs.v.data[3 * q]);
        f.push_back({"solid_nodes", solid});
        // In the input's units (the fields are normalised by v_unit, core/fields.h).
        f.push_back({"v_scale", num(fs.vScale * fs.vUnit)});
        f.push_back({"f_scale", num(fs.fScale)});
        f.push_back({"vorticity_max", num(fs.contextMax * fs.vUnit)});
        f.push_back({"context_range", Json::array({num(0), num(fs.contextHigh * fs.vUnit)})});
        f.push_back({"dvr_opacity", num(contextOpacity(RenderOptions{}, fs.v.lattice,
                                                       {fs.fScale, fs.vScale, fs.contextMax, -1, fs.vUnit, fs.contextHigh,
                                                        fs.contextFill}))});
    } catch (const Error& e) {
        f.push_back({"derived", std::string("not computed: ") + e.what()});
    }
    return f;
}

// The text form of a value: strings without quotes, numbers as %.10g, lists as "[a, b, c]".
std::string text(const Json& v) {
    if (v.is_string()) return v.get<std::string>();
    if (v.is_array()) {
        std::string r = "[";
        for (std::size_t i = 0; i < v.size(); ++i) r += (i ? ", " : "") + text(v[i]);
        return r + "]";
    }
    if (v.is_number_float()) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.10g", v.get<double>());
        return buf;
    }
    return jsonText(v);
}

}  // namespace

int runInfo(const Command& c) {
    checkTimeAllowed(c.in);
    const bool named = !findGenerator(c.in.input) && !c.in.series;
    const bool container = named && isPvbFile(c.in.input);
    std::vector<Fact> facts = named && isPvbSeries(c.in.input) ? seriesFacts(c)
                              : container                      ? containerFacts(c.in.input)
                                                               : inputFacts(c);
    if (c.json) {
        Json j;
        for (const Fact& f : facts) j[f.key] = f.value;
        std::printf("%s\n", jsonText(j).c_str());
    } else {
        for (const Fact& f : facts) std::printf("%-24s %s\n", (f.key + ":").c_str(), text(f.value).c_str());
    }
    return 0;
}

}  // namespace pv
