// The table of what each subcommand writes, and the one check of an -o path against it.
#include "core/output_formats.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "core/error.h"

namespace pv {

namespace {

const std::vector<std::pair<std::string, std::vector<OutputChoice>>>& table() {
    static const std::vector<std::pair<std::string, std::vector<OutputChoice>>> t = {
        {"generate", {{".nhdr", OutputFormat::NrrdDetached}, {".nrrd", OutputFormat::NrrdAttached},
                      {".raw", OutputFormat::Raw}, {".vti", OutputFormat::VtkImageData}}},
        {"extract", {{".vtk", OutputFormat::VtkLegacy}, {".vtp", OutputFormat::VtkPolyData}}},
        {"render", {{".png", OutputFormat::Png}}},
        {"view", {{".png", OutputFormat::Png}}},
        {"convert", {{".pvb", OutputFormat::Pvb}, {".nrrd", OutputFormat::NrrdAttached}, {".nhdr", OutputFormat::NrrdDetached}}},
    };
    return t;
}

// A FIFO or character device is written in place, under a name that need not say what it carries; a directory or
// another kind of file is no output at all, which the writer (core/atomic_file.h) says better than an extension can.
bool notRegular(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode);
}

}  // namespace

const std::vector<OutputChoice>& outputChoices(const std::string& command) {
    for (const auto& [name, choices] : table())
        if (name == command) return choices;
    throw Error("internal: '" + command + "' writes no -o file");
}

std::string outputFilesText(const std::string& command) {
    const std::vector<OutputChoice>& c = outputChoices(command);
    std::string s = "a ";
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (i > 0) s += i + 1 == c.size() ? " or " : ", ";
        s += c[i].extension;
    }
    return s + " file";
}

OutputFormat outputFormat(const std::string& command, const std::string& path, const std::string& option) {
    const std::vector<OutputChoice>& choices = outputChoices(command);
    if (notRegular(path)) return choices.front().format;
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
    for (const OutputChoice& c : choices)
        if (ext == c.extension) return c.format;
    throw Error(option + " '" + path + "': " + command + " writes " + outputFilesText(command) +
                (ext.empty() ? ", and this name has no extension" : ", not " + ext));
}

}  // namespace pv
