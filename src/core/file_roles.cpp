// The pairwise checks of the file-role table: every output against every input and every standing output.
#include "core/file_roles.h"

#include <filesystem>

#include "core/error.h"
#include "core/files.h"

namespace pv {

bool samePath(const std::string& a, const std::string& b) {
    if (fileIdOf(a) && fileIdOf(b)) return sameFile(a, b);
    namespace fs = std::filesystem;
    std::error_code ea, eb;
    const fs::path ca = fs::weakly_canonical(a, ea), cb = fs::weakly_canonical(b, eb);
    return !ea && !eb && ca == cb;
}

namespace {
// A front end and the library below it may both name a file in the same role (the CLI checks the viewer's frame
// log before the viewer adds it): that is one entry, not a clash.
bool listed(const std::vector<FileRoles::Entry>& entries, const std::string& role, const std::string& path) {
    for (const FileRoles::Entry& e : entries)
        if (e.role == role && e.path == path) return true;
    return false;
}
}  // namespace

void FileRoles::input(const std::string& role, const std::string& path) {
    if (!path.empty() && !listed(inputs_, role, path)) inputs_.push_back({role, path});
}

void FileRoles::checkWrite(const std::string& role, const std::string& path) const {
    if (path.empty()) return;
    // An input that does not exist is no file to protect (its reader reports it), so inputs go by identity only.
    for (const Entry& i : inputs_)
        if (fileIdOf(i.path) && sameFile(i.path, path))
            throw Error(role + " '" + path + "' is " + i.role + " '" + i.path + "'; refusing to overwrite an input");
    for (const Entry& o : outputs_)
        if (samePath(o.path, path))
            throw Error(o.role + " '" + o.path + "' and " + role + " '" + path + "' name the same file; each output needs its own");
}

void FileRoles::output(const std::string& role, const std::string& path) {
    if (path.empty() || listed(outputs_, role, path)) return;
    checkWrite(role, path);
    outputs_.push_back({role, path});
}

}  // namespace pv
