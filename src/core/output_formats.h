// What each subcommand's -o may name: the one policy, by extension, that the CLI and the Python module share.
#pragma once
#include <string>
#include <vector>

namespace pv {

enum class OutputFormat {
    Png,           // render, view: an RGBA image
    VtkLegacy,     // extract: "# vtk DataFile Version 3.0" POLYDATA (core/vtk_write.h)
    VtkPolyData,   // extract: VTK XML PolyData, raw appended (core/vtp_write.h)
    Pvb,           // convert: a sparse brick container (or a series index)
    NrrdAttached,  // generate, convert (a dense velocity snapshot): one .nrrd file
    NrrdDetached,  // generate, convert: a .nhdr header beside its .raw data
    Raw,           // generate: bare little-endian float32
    VtkImageData,  // generate: VTK XML ImageData, raw appended
};

// The extensions `command` writes ("generate", "extract", "render", "view", "convert"), each with its format; the
// first is what a character device or FIFO gets (-o /dev/stdout), whose name says nothing. Throws pv::Error for a
// command that writes no -o.
struct OutputChoice {
    const char* extension;  // lower case, with the dot
    OutputFormat format;
};
const std::vector<OutputChoice>& outputChoices(const std::string& command);

// The format `command` writes to `path`, from its extension in any case. A character device or FIFO is written in
// place (core/atomic_file.h) in the command's first format; so is any other existing path but a regular file, for
// the writer to refuse (a directory). Throws pv::Error with one line for any other extension,
// or none, naming `option` (the flag that gave the path): "-o 'x.jpg': render writes a .png file, not .jpg".
OutputFormat outputFormat(const std::string& command, const std::string& path, const std::string& option = "-o");

// "a .vtk or .vtp file", for help texts and messages.
std::string outputFilesText(const std::string& command);

}  // namespace pv
