// VTK XML files with raw appended data (.vtp, .vti): the arrays' tags, their offsets and the appended block.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace pv {

// Collects a file's data arrays, then writes "<VTKFile ...>", the caller's XML with the arrays' tags in it, and the
// <AppendedData encoding="raw"> section: each array a UInt64 byte count and its bytes, in the host's byte order
// (which the header declares). Readable by VTK's vtkXMLReader family (ParaView) and pvcast's .vti reader.
class VtkXmlAppended {
public:
    // The <DataArray .../> tag of an array of `type` ("Float32", "Int32", "Int64") values, `components` per tuple,
    // whose `bytes` at `data` go into the appended block: they must stay alive and unchanged until write().
    std::string array(const char* type, const std::string& name, int components, const void* data, std::size_t bytes);
    template <class T>
    std::string array(const char* type, const std::string& name, int components, const std::vector<T>& v) {
        return array(type, name, components, v.data(), v.size() * sizeof(T));
    }
    // Writes the whole file atomically: `dataset` ("PolyData", "ImageData") is the file type, `body` the XML inside
    // <VTKFile> (the arrays' tags in it). Throws pv::Error.
    void write(const std::string& path, const char* dataset, const std::string& body) const;

private:
    struct Block {
        const void* data;
        std::uint64_t bytes;
    };
    std::vector<Block> blocks_;
    std::uint64_t appendedBytes_ = 0;
};

// A number as VTK XML attributes take it, with round-trip precision (%.17g).
std::string xmlNumber(double x);

}  // namespace pv
