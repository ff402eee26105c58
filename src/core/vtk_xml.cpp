// The raw appended block of VTK XML files and the <VTKFile> wrapper around a caller's XML.
#include "core/vtk_xml.h"

#include <cstdio>
#include <cstring>

#include "core/atomic_file.h"

namespace pv {

namespace {

bool hostIsLittle() {
    const std::uint16_t one = 1;
    unsigned char first;
    std::memcpy(&first, &one, 1);
    return first == 1;
}

}  // namespace

std::string xmlNumber(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
}

std::string VtkXmlAppended::array(const char* type, const std::string& name, int components, const void* data,
                                  std::size_t bytes) {
    const std::uint64_t offset = appendedBytes_;
    blocks_.push_back({data, bytes});
    appendedBytes_ += sizeof(std::uint64_t) + bytes;
    return std::string("<DataArray type=\"") + type + "\" Name=\"" + name + "\" NumberOfComponents=\"" +
           std::to_string(components) + "\" format=\"appended\" offset=\"" + std::to_string(offset) + "\"/>\n";
}

void VtkXmlAppended::write(const std::string& path, const char* dataset, const std::string& body) const {
    std::string head = std::string("<?xml version=\"1.0\"?>\n<VTKFile type=\"") + dataset +
                       "\" version=\"1.0\" byte_order=\"" + (hostIsLittle() ? "LittleEndian" : "BigEndian") +
                       "\" header_type=\"UInt64\">\n" + body + "<AppendedData encoding=\"raw\">\n_";
    const std::string tail = "\n</AppendedData>\n</VTKFile>\n";
    AtomicFile out(path);
    out.write(head.data(), head.size());
    for (const Block& b : blocks_) {
        out.write(&b.bytes, sizeof b.bytes);  // header_type UInt64: each block's size before its bytes
        out.write(b.data, b.bytes);
    }
    out.write(tail.data(), tail.size());
    out.commit();
}

}  // namespace pv
