// Gathers the facts `pvcast info` prints as key/value pairs, then formats them as text or JSON.
#include "cli/info.h"

#include <cstdio>
#include <sstream>
#include <utility>
#include <vector>

#include "input/input.h"
#include "core/generators.h"
#include "core/json_text.h"
#include "container/pvb_file.h"

namespace pv {

namespace {

// A value is either a bare JSON token (number) or a string to be quoted.
struct Fact {
    std::string key, value;
    bool quoted;
};

std::string num(double x) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.10g", x);
    return buf;
}

std::string triple(const double* a) { return "[" + num(a[0]) + ", " + num(a[1]) + ", " + num(a[2]) + "]"; }

void latticeFacts(std::vector<Fact>& f, const Lattice& L) {
    double dims[3] = {double(L.dims[0]), double(L.dims[1]), double(L.dims[2])};
    Vec3d hi = L.upper();
    f.push_back({"dims", triple(dims), false});
    f.push_back({"bbox_min", triple(L.origin.data()), false});
    f.push_back({"bbox_max", triple(hi.data()), false});
    f.push_back({"spacing", triple(L.spacing.data()), false});
}

std::vector<Fact> containerFacts(const std::string& path) {
    PvbFile file(path);
    const PvbHeader& h = file.header();
    std::vector<Fact> f;
    f.push_back({"kind", "pvb container version " + std::to_string(h.version), true});
    latticeFacts(f, file.info().lattice);
    const auto& tree = file.mask().tree();
    f.push_back({"leaves", num(tree.nodeCount(0)), false});
    f.push_back({"lower_nodes", num(tree.nodeCount(1)), false});
    f.push_back({"upper_nodes", num(tree.nodeCount(2)), false});
    double cells = double(h.dims[0] - 1) * (h.dims[1] - 1) * (h.dims[2] - 1);
    f.push_back({"active_cells", num(double(h.activeVoxels)), false});
    f.push_back({"active_fraction", num(double(h.activeVoxels) / cells), false});
    f.push_back({"mask_bytes", num(double(h.maskSize)), false});
    double comp = double(file.compressedBytes()), raw = double(h.rawBrickBytes);
    f.push_back({"compressed_brick_bytes", num(comp), false});
    f.push_back({"raw_brick_bytes", num(raw), false});
    f.push_back({"compression_ratio", num(comp > 0 ? raw / comp : 0), false});
    f.push_back({"file_bytes", num(double(file.fileBytes())), false});
    f.push_back({"radius", num(h.radius), false});
    f.push_back({"f_scale", num(h.fScale), false});
    f.push_back({"v_scale", num(h.vScale), false});
    f.push_back({"min_strength", num(h.minStrength), false});
    std::istringstream prov(file.info().provenance);
    std::string line;
    while (std::getline(prov, line)) {
        auto colon = line.find(": ");
        if (colon != std::string::npos) f.push_back({"provenance_" + line.substr(0, colon), line.substr(colon + 2), true});
    }
    return f;
}

std::vector<Fact> inputFacts(const Command& c) {
    auto reader = inputFactory(c.in, c.timeSeries)();
    std::vector<Fact> f;
    f.push_back({"kind", reader->description(), true});
    latticeFacts(f, reader->lattice());
    f.push_back({"components", num(reader->components()), false});
    double raw = double(reader->lattice().nodeCount()) * reader->components() * 4;
    f.push_back({"float32_bytes", num(raw), false});
    return f;
}

}  // namespace

int runInfo(const Command& c) {
    bool container = !findGenerator(c.in.input) && isPvbFile(c.in.input);
    std::vector<Fact> facts = container ? containerFacts(c.in.input) : inputFacts(c);
    if (c.json) {
        std::printf("{");
        for (std::size_t i = 0; i < facts.size(); ++i)
            std::printf("%s\"%s\": %s", i ? ", " : "", facts[i].key.c_str(),
                        facts[i].quoted ? jsonQuote(facts[i].value).c_str() : facts[i].value.c_str());
        std::printf("}\n");
    } else {
        for (const Fact& f : facts) std::printf("%-24s %s\n", (f.key + ":").c_str(), f.value.c_str());
    }
    return 0;
}

}  // namespace pv
