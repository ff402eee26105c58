// Reads ParaView camera configurations with expat and writes them in the layout ParaView itself writes.
#include "render/camera_file.h"

#include <expat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <sstream>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/files.h"
#include "core/printable.h"
#include "render/exact_decimal.h"

namespace pv {

namespace {

// A camera file ParaView writes is about 2 kB; a megabyte leaves room for comments and any formatting.
constexpr std::size_t kMaxCameraFileBytes = std::size_t(1) << 20;
// The most elements a property may declare or index: ParaView's camera properties have at most 3.
constexpr int kMaxElements = 64;

// One <Property>: its declared element count and the values by index (NaN until an <Element> sets one).
struct Property {
    int declared = -1;
    std::vector<double> values;
};

// The parse state: the properties of the RenderView proxy and the first error met.
struct PvccParse {
    int depth = 0;
    bool rootSeen = false, inView = false;
    int viewDepth = -1;
    std::string current;  // the property being read
    std::map<std::string, Property> props;
    std::string error;
    XML_Parser parser = nullptr;
};

void fail(PvccParse& st, const std::string& error) {
    if (st.error.empty()) st.error = error;
    XML_StopParser(st.parser, XML_FALSE);
}

// ParaView's camera files have no DTD; refusing one leaves expat no entities to expand (no "billion laughs").
void onDoctype(void* user, const XML_Char*, const XML_Char*, const XML_Char*, int) {
    fail(*static_cast<PvccParse*>(user), "declares a DOCTYPE, which ParaView camera files never have");
}

const char* attr(const XML_Char** atts, const char* name) {
    for (int i = 0; atts[i]; i += 2)
        if (std::strcmp(atts[i], name) == 0) return atts[i + 1];
    return nullptr;
}

// A number that underflows (5e-324) is still a number: only an overflow (ERANGE with HUGE_VAL) is refused.
bool parseNumber(const char* s, double& out) {
    if (!s || !*s) return false;
    char* end = nullptr;
    errno = 0;
    out = std::strtod(s, &end);
    return *end == '\0' && std::isfinite(out) && (errno == 0 || (errno == ERANGE && std::abs(out) < 1));
}

void onStart(void* user, const XML_Char* name, const XML_Char** atts) {
    auto& st = *static_cast<PvccParse*>(user);
    ++st.depth;
    if (!st.error.empty()) return;
    if (st.depth == 1) {
        if (std::strcmp(name, "PVCameraConfiguration") != 0)
            fail(st, "is not a ParaView camera configuration (root element <" + shown(name) + ">)");
        st.rootSeen = true;
        return;
    }
    if (std::strcmp(name, "Proxy") == 0 && st.depth == 2) {
        const char* group = attr(atts, "group");
        st.inView = group && std::strcmp(group, "views") == 0;
        st.viewDepth = st.depth;
        return;
    }
    if (!st.inView) return;
    if (std::strcmp(name, "Property") == 0 && st.depth == 3) {
        const char* pname = attr(atts, "name");
        st.current = pname ? pname : "";
        double n = -1;
        if (const char* count = attr(atts, "number_of_elements"))
            if (!parseNumber(count, n) || n < 0 || n > kMaxElements || n != std::floor(n))
                return fail(st, "property " + shown(st.current) + " has a bad number_of_elements '" + shown(count) + "'");
        Property& p = st.props[st.current];
        p.declared = int(n);
        if (n > 0) p.values.assign(std::size_t(n), std::nan(""));
        return;
    }
    if (std::strcmp(name, "Element") == 0 && st.depth == 4 && !st.current.empty()) {
        Property& p = st.props[st.current];
        double index = -1, value = 0;
        const char* vs = attr(atts, "value");
        // Without number_of_elements the index alone would size the vector: bounded like a declared count.
        if (!parseNumber(attr(atts, "index"), index) || index < 0 || index != std::floor(index) ||
            index >= (p.declared >= 0 ? p.declared : kMaxElements))
            fail(st, "property " + shown(st.current) + " has an element with a bad index");
        else if (!parseNumber(vs, value))
            fail(st, "property " + shown(st.current) + " has a value that is not a finite number: '" + shown(vs ? vs : "") + "'");
        else {
            if (p.values.size() <= std::size_t(index)) p.values.resize(std::size_t(index) + 1, std::nan(""));
            p.values[std::size_t(index)] = value;
        }
    }
}

void onEnd(void* user, const XML_Char* name) {
    auto& st = *static_cast<PvccParse*>(user);
    if (st.depth == 3 && std::strcmp(name, "Property") == 0) st.current.clear();
    if (st.depth == st.viewDepth) st.inView = false;
    --st.depth;
}

// The n values of a required property, complete.
std::vector<double> values(const PvccParse& st, const std::string& name, std::size_t n, bool required) {
    auto it = st.props.find(name);
    if (it == st.props.end()) {
        if (required) throw Error("has no " + name + " property");
        return {};
    }
    const std::vector<double>& v = it->second.values;
    if (v.size() != n) throw Error("property " + name + " has " + std::to_string(v.size()) + " elements, not " + std::to_string(n));
    for (double x : v)
        if (std::isnan(x)) throw Error("property " + name + " lacks an element");
    return v;
}

void property(std::ostringstream& out, const char* name, const std::vector<double>& v) {
    out << "    <Property name=\"" << name << "\" id=\"1." << name << "\" number_of_elements=\"" << v.size() << "\">\n";
    for (std::size_t i = 0; i < v.size(); ++i) out << "      <Element index=\"" << i << "\" value=\"" << exactDecimal(v[i]) << "\"/>\n";
    out << "    </Property>\n";
}

}  // namespace

CameraSpec readPvcc(const std::string& path) { return parsePvcc(readInputFile(path, kMaxCameraFileBytes, "camera file"), path); }

CameraSpec parsePvcc(const std::string& xml, const std::string& path) {
    PvccParse st;
    std::unique_ptr<XML_ParserStruct, void (*)(XML_Parser)> parser(XML_ParserCreate(nullptr), XML_ParserFree);
    if (!parser) throw Error("out of memory reading camera file '" + path + "'");
    st.parser = parser.get();
    XML_SetUserData(parser.get(), &st);
    XML_SetElementHandler(parser.get(), onStart, onEnd);
    XML_SetStartDoctypeDeclHandler(parser.get(), onDoctype);
    if (XML_Parse(parser.get(), xml.data(), int(xml.size()), XML_TRUE) == XML_STATUS_ERROR && st.error.empty())
        throw Error("camera file '" + path + "' is not XML: " + XML_ErrorString(XML_GetErrorCode(parser.get())) +
                    " at line " + std::to_string(XML_GetCurrentLineNumber(parser.get())));
    try {
        if (!st.error.empty()) throw Error(st.error);
        if (!st.rootSeen) throw Error("is empty");
        const auto pos = values(st, "CameraPosition", 3, true);
        const auto focal = values(st, "CameraFocalPoint", 3, true);
        const auto up = values(st, "CameraViewUp", 3, true);
        const auto angle = values(st, "CameraViewAngle", 1, false);
        const auto parallel = values(st, "CameraParallelProjection", 1, false);
        if (!parallel.empty() && parallel[0] != 0)
            throw Error("uses a parallel projection, which pvcast does not render (it renders perspective views)");
        CameraSpec c;
        c.position = Vec3d{pos[0], pos[1], pos[2]};
        c.target = Vec3d{focal[0], focal[1], focal[2]};
        c.up = Vec3d{up[0], up[1], up[2]};
        if (!angle.empty()) c.fovDeg = angle[0];
        if (!(c.fovDeg > 0 && c.fovDeg < 180)) throw Error("has a CameraViewAngle outside (0, 180) degrees");
        return c;
    } catch (const Error& e) {
        throw Error("camera file '" + path + "' " + e.what());
    }
}

std::string pvccText(const CameraSpec& c) {
    if (!c.position || !c.target) throw Error("internal: a camera file needs an explicit position and target");
    const Vec3d &p = *c.position, &f = *c.target;
    const double dist = std::sqrt((p[0] - f[0]) * (p[0] - f[0]) + (p[1] - f[1]) * (p[1] - f[1]) + (p[2] - f[2]) * (p[2] - f[2]));
    std::ostringstream out;
    out << "<?xml version=\"1.0\"?>\n"
        << "<PVCameraConfiguration description=\"ParaView camera configuration\" version=\"1.0\">\n"
        << "  <Proxy group=\"views\" type=\"RenderView\" id=\"1\" servers=\"21\">\n";
    property(out, "CameraPosition", {p[0], p[1], p[2]});
    property(out, "CameraFocalPoint", {f[0], f[1], f[2]});
    property(out, "CameraViewUp", {c.up[0], c.up[1], c.up[2]});
    property(out, "CenterOfRotation", {f[0], f[1], f[2]});
    property(out, "RotationFactor", {1});
    property(out, "CameraViewAngle", {c.fovDeg});
    // What a parallel projection of the same view would show: half the view's height at the focal point.
    property(out, "CameraParallelScale", {dist * std::tan(c.fovDeg * M_PI / 360.0)});
    property(out, "CameraParallelProjection", {0});
    out << "  </Proxy>\n</PVCameraConfiguration>\n";
    return out.str();
}

void writePvcc(const std::string& path, const CameraSpec& camera) { writeFileAtomically(path, pvccText(camera)); }

}  // namespace pv
