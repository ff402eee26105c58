// expandFrameList: a glob pattern, a comma-separated list or an @list file, in natural (frame2 < frame10) order.
#include <glob.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <memory>

#include "converter/text_parse.h"
#include "converter/text_scanner.h"
#include "converter/volume_reader.h"
#include "core/error.h"

namespace pv {

namespace {

// Digit runs compare by value (leading zeros ignored), everything else byte by byte.
bool naturalLess(const std::string& a, const std::string& b) {
    std::size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
        const bool da = std::isdigit(static_cast<unsigned char>(a[i])), db = std::isdigit(static_cast<unsigned char>(b[j]));
        if (da && db) {
            std::size_t ei = i, ej = j;
            while (ei < a.size() && std::isdigit(static_cast<unsigned char>(a[ei]))) ++ei;
            while (ej < b.size() && std::isdigit(static_cast<unsigned char>(b[ej]))) ++ej;
            std::size_t zi = i, zj = j;
            while (zi + 1 < ei && a[zi] == '0') ++zi;
            while (zj + 1 < ej && b[zj] == '0') ++zj;
            if (ei - zi != ej - zj) return ei - zi < ej - zj;
            const int c = a.compare(zi, ei - zi, b, zj, ej - zj);
            if (c != 0) return c < 0;
            i = ei;
            j = ej;
        } else {
            if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
            ++i;
            ++j;
        }
    }
    if ((a.size() - i) != (b.size() - j)) return a.size() - i < b.size() - j;
    return a < b;  // equal up to leading zeros: any fixed order
}

std::vector<std::string> fromListFile(const std::string& listPath) {
    SharedFile file;
    try {
        file = openShared(listPath);  // a regular file only: reading a FIFO would block
    } catch (const Error& e) {
        std::string m = e.what();  // "cannot open '<list>': why" -> "cannot open frame list '<list>': why"
        if (m.rfind("cannot open '", 0) == 0) m.insert(12, "frame list ");
        throw Error(m);
    }
    TextScanner in(file, 0, file->size());
    const std::filesystem::path dir = std::filesystem::path(listPath).parent_path();
    std::vector<std::string> out;
    std::string line;
    while (in.line(line, 4096)) {
        line = text::trim(line);
        if (line.empty() || line[0] == '#') continue;
        std::filesystem::path p(line);
        out.push_back(p.is_relative() ? (dir / p).string() : line);
    }
    if (out.empty()) throw Error("frame list '" + listPath + "' names no files");
    return out;
}

std::vector<std::string> fromGlob(const std::string& pattern) {
    glob_t g{};
    const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
    std::unique_ptr<glob_t, void (*)(glob_t*)> guard(&g, globfree);
    if (rc == GLOB_NOMATCH) throw Error("no files match '" + pattern + "'");
    if (rc != 0) throw Error("cannot expand '" + pattern + "': glob failed");
    return std::vector<std::string>(g.gl_pathv, g.gl_pathv + g.gl_pathc);
}

}  // namespace

std::vector<std::string> expandFrameList(const std::string& globOrList) {
    std::vector<std::string> out;
    if (!globOrList.empty() && globOrList[0] == '@') {
        out = fromListFile(globOrList.substr(1));
    } else if (globOrList.find(',') != std::string::npos) {
        std::size_t start = 0;
        while (true) {
            const std::size_t comma = globOrList.find(',', start);
            const std::string item = text::trim(globOrList.substr(start, comma == std::string::npos ? comma : comma - start));
            if (item.empty()) throw Error("empty entry in frame list '" + globOrList + "'");
            out.push_back(item);
            if (comma == std::string::npos) break;
            start = comma + 1;
        }
    } else {
        if (text::trim(globOrList).empty()) throw Error("empty frame list");
        out = fromGlob(globOrList);
    }
    std::stable_sort(out.begin(), out.end(), naturalLess);
    return out;
}

}  // namespace pv
