// Turns input options into readers and field sets; the single place where inputs are recognized.
#include "input/input.h"

#include <filesystem>

#include "converter/generator_reader.h"
#include "core/error.h"
#include "core/generators.h"

namespace pv {

ReaderOptions readerOptions(const InputOptions& in) {
    ReaderOptions ro;
    ro.dims = in.dims;
    ro.haveDims = in.dims[0] > 0;
    ro.origin = in.origin;
    ro.spacing = in.spacing;
    ro.rawType = in.type == "f64" ? ReaderOptions::Type::Float64 : ReaderOptions::Type::Float32;
    ro.bigEndian = in.endian == "big";
    ro.components = in.components;
    ro.array = in.array;
    ro.grid = in.grid;
    ro.dt = in.dt;
    ro.maskArray = in.maskArray;
    return ro;
}

void addInputRoles(FileRoles& roles, const InputOptions& in, bool timeSeries) {
    if (in.input.empty() || findGenerator(in.input)) return;
    if (timeSeries) {
        try {
            for (const std::string& f : expandFrameList(in.input)) roles.input("the input frame", f);
        } catch (const Error&) {
        }
        if (in.input[0] == '@') roles.input("the frame list", in.input.substr(1));
    } else {
        roles.input("the input", in.input);
    }
    if (in.w != "a" && in.w != "b" && !in.w.empty()) roles.input("the w file", in.w);
}

ReaderFactory inputFactory(const InputOptions& in, bool timeSeries) {
    if (findGenerator(in.input)) return [in] { return openGenerator(in.input, in.dims, in.time); };
    ReaderOptions ro = readerOptions(in);
    if (timeSeries) {
        std::vector<std::string> frames = expandFrameList(in.input);
        return [frames, ro] { return openTimeSeries(frames, ro); };
    }
    if (!std::filesystem::exists(in.input) && in.input.find('.') == std::string::npos &&
        in.input.find('/') == std::string::npos)
        throw Error("'" + in.input + "' is neither a data set name nor an existing file");
    return [path = in.input, ro] { return openVolume(path, ro); };
}

FieldSet loadFields(VolumeReader& v, const std::string& name, const WChoice& w, VolumeReader* userW, bool nanAsSolid) {
    if (v.components() != 3)
        throw Error("'" + name + "' holds " + std::to_string(v.components()) +
                    " components per node; a velocity field needs 3");
    checkDims(v.lattice().dims, 3);  // the dense path holds the whole field: refuse before allocating
    const NanPolicy nan = nanAsSolid ? NanPolicy::Solid : NanPolicy::Refuse;
    auto read = [&](VolumeReader& r, const std::string& what) {
        Grid g(r.lattice(), r.components());
        const MarkCounts m = readMarked(r, 0, r.lattice().dims[2], g.data.data(), nan);
        if (m.nonFinite)
            throw Error("'" + what + "' contains " + std::to_string(m.nonFinite) +
                        " NaN/Inf values; refusing (--nan-as-solid leaves their nodes out as no fluid)");
        return g;
    };
    Grid g = read(v, name);
    if (w.kind != WChoice::File) return deriveFields(std::move(g), w);
    if (!userW) throw Error("w file '" + w.path + "' was not loaded");
    Grid user = read(*userW, w.path);
    return deriveFields(std::move(g), w, &user);
}

FieldSet loadFields(const InputOptions& in, bool timeSeries) {
    auto reader = inputFactory(in, timeSeries)();
    WChoice w = WChoice::parse(in.w);
    if (w.kind != WChoice::File) return loadFields(*reader, in.input, w, nullptr, in.nanAsSolid);
    // A raw w shares v's geometry unless the command line says otherwise.
    ReaderOptions ro = readerOptions(in);
    ro.dims = reader->lattice().dims;
    ro.haveDims = true;
    ro.origin = reader->lattice().origin;
    ro.spacing = reader->lattice().spacing;
    ro.maskArray.clear();  // the mask belongs to v
    auto wr = openVolume(w.path, ro);
    return loadFields(*reader, in.input, w, wr.get(), in.nanAsSolid);
}

}  // namespace pv
