// Parses viewer scripts: one event per line, words separated by blanks, numbers checked where they are read.
#include "viewer/script.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/files.h"
#include "core/printable.h"

namespace pv {

namespace {

// Scripts are small: a megabyte is some 50000 events. A line holds one event, a few hundred bytes with its flags.
constexpr std::size_t kMaxScriptBytes = std::size_t(16) << 20;
constexpr std::size_t kMaxLineBytes = 4096;
// The largest motion one step may ask for: an orbit of 1e308 degrees made the camera NaN (and `wait` spin
// forever), and no script needs more than a million degrees, window heights or a zoom by a million.
constexpr double kMaxMotion = 1e6;

double number(const std::string& word, const std::string& what) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(word.c_str(), &end);
    // An underflow (5e-324) is a number still; an overflow is not.
    if (word.empty() || *end || !std::isfinite(v) || (errno && !(errno == ERANGE && std::abs(v) < 1)))
        throw Error(what + " must be a number, not '" + shown(word) + "'");
    return v;
}

// A number within [-1e6, 1e6].
double motion(const std::string& word, const std::string& what) {
    const double v = number(word, what);
    if (!(std::abs(v) <= kMaxMotion)) throw Error(what + " must lie between -1e6 and 1e6, not " + shown(word));
    return v;
}

int frameCount(const std::vector<std::string>& w, std::size_t at) {
    if (w.size() <= at) return 1;
    const double n = number(w[at], "the frame count");
    if (n < 1 || n > 100000 || n != std::floor(n)) throw Error("the frame count must be a whole number from 1 to 100000");
    return int(n);
}

void arity(const std::vector<std::string>& w, std::size_t lo, std::size_t hi, const std::string& usage) {
    if (w.size() < lo || w.size() > hi) throw Error("usage: " + usage);
}

ScriptStep parseLine(const std::vector<std::string>& words) {
    static const std::map<std::string, ScriptStep::Kind> kinds{
        {"orbit", ScriptStep::Orbit},          {"zoom", ScriptStep::Zoom},
        {"pan", ScriptStep::Pan},              {"set", ScriptStep::Set},
        {"view", ScriptStep::View},            {"wait", ScriptStep::Wait},
        {"frames", ScriptStep::Frames},
        {"screenshot", ScriptStep::Screenshot}, {"capture", ScriptStep::Capture},
        {"save-camera", ScriptStep::SaveCamera}, {"load-camera", ScriptStep::LoadCamera},
        {"print-command", ScriptStep::PrintCommand}, {"panel", ScriptStep::Panel},
        {"help", ScriptStep::Help},            {"time", ScriptStep::Time},
        {"play", ScriptStep::Play},            {"quit", ScriptStep::Quit}};
    auto it = kinds.find(words[0]);
    if (it == kinds.end()) throw Error("unknown event '" + shown(words[0]) + "'");
    ScriptStep s{it->second, std::vector<std::string>(words.begin() + 1, words.end())};
    const std::vector<std::string>& w = s.args;
    switch (s.kind) {
        case ScriptStep::Orbit:
            arity(w, 1, 3, "orbit AZIMUTH [ELEVATION [FRAMES]]");
            s.a = motion(w[0], "the azimuth");
            s.b = w.size() > 1 ? motion(w[1], "the elevation") : 0;
            s.frames = frameCount(w, 2);
            break;
        case ScriptStep::Zoom:
            arity(w, 1, 2, "zoom FACTOR [FRAMES]");
            s.a = number(w[0], "the zoom factor");
            if (!(s.a >= 1 / kMaxMotion && s.a <= kMaxMotion)) throw Error("the zoom factor must lie between 1e-6 and 1e6");
            s.frames = frameCount(w, 1);
            break;
        case ScriptStep::Pan:
            arity(w, 2, 3, "pan RIGHT UP [FRAMES]");
            s.a = motion(w[0], "the pan to the right");
            s.b = motion(w[1], "the pan upward");
            s.frames = frameCount(w, 2);
            break;
        case ScriptStep::Frames:
            arity(w, 1, 1, "frames N");
            s.frames = frameCount(w, 0);
            break;
        case ScriptStep::Time:
            arity(w, 1, 1, "time T");
            s.a = number(w[0], "the time");
            break;
        case ScriptStep::Play:
            arity(w, 1, 1, "play N");
            s.frames = frameCount(w, 0);
            break;
        case ScriptStep::Set:
            if (w.empty() || w[0].rfind("--", 0) != 0) throw Error("usage: set --FLAG [VALUE...] (render flags)");
            break;
        case ScriptStep::View:
            arity(w, 1, 1, "view far|close-up|reset");
            if (w[0] != "far" && w[0] != "close-up" && w[0] != "reset") throw Error("usage: view far|close-up|reset");
            break;
        case ScriptStep::Panel:
        case ScriptStep::Help:
            arity(w, 1, 1, words[0] + " on|off");
            if (w[0] != "on" && w[0] != "off") throw Error("usage: " + words[0] + " on|off");
            break;
        case ScriptStep::Wait:
        case ScriptStep::Quit: arity(w, 0, 0, words[0]); break;
        default: arity(w, 1, 1, words[0] + " FILE"); break;
    }
    return s;
}

}  // namespace

bool ScriptStep::writes() const {
    return kind == Screenshot || kind == Capture || kind == SaveCamera || kind == PrintCommand;
}

std::vector<ScriptStep> parseScript(const std::string& text, const std::string& path) {
    std::vector<ScriptStep> steps;
    std::istringstream in(text);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
        try {
            if (line.size() > kMaxLineBytes)
                throw Error("the line is longer than " + std::to_string(kMaxLineBytes) + " bytes (it starts '" + shown(line) + "')");
            const std::size_t hash = line.find('#');
            if (hash != std::string::npos) line.resize(hash);
            std::istringstream words(line);
            std::vector<std::string> w;
            for (std::string word; words >> word;) w.push_back(word);
            if (w.empty()) continue;
            steps.push_back(parseLine(w));
            steps.back().line = n;
            steps.back().word = w[0];
        } catch (const Error& e) {
            throw Error(path + ":" + std::to_string(n) + ": " + e.what());
        }
    }
    return steps;
}

std::vector<ScriptStep> readScript(const std::string& path) {
    return parseScript(readInputFile(path, kMaxScriptBytes, "script"), path);
}

}  // namespace pv
