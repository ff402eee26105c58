// Parses viewer scripts: one event per line, words separated by blanks, numbers checked where they are read.
#include "viewer/script.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.h"

namespace pv {

namespace {

double number(const std::string& word, const std::string& what) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(word.c_str(), &end);
    if (word.empty() || *end || errno || !std::isfinite(v)) throw Error(what + " must be a number, not '" + word + "'");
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
    if (it == kinds.end()) throw Error("unknown event '" + words[0] + "'");
    ScriptStep s{it->second, std::vector<std::string>(words.begin() + 1, words.end())};
    const std::vector<std::string>& w = s.args;
    switch (s.kind) {
        case ScriptStep::Orbit:
            arity(w, 1, 3, "orbit AZIMUTH [ELEVATION [FRAMES]]");
            s.a = number(w[0], "the azimuth");
            s.b = w.size() > 1 ? number(w[1], "the elevation") : 0;
            s.frames = frameCount(w, 2);
            break;
        case ScriptStep::Zoom:
            arity(w, 1, 2, "zoom FACTOR [FRAMES]");
            s.a = number(w[0], "the zoom factor");
            if (!(s.a > 0)) throw Error("the zoom factor must be positive");
            s.frames = frameCount(w, 1);
            break;
        case ScriptStep::Pan:
            arity(w, 2, 3, "pan RIGHT UP [FRAMES]");
            s.a = number(w[0], "the pan to the right");
            s.b = number(w[1], "the pan upward");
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

std::vector<ScriptStep> readScript(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw Error("cannot read script '" + path + "': " + std::strerror(errno));
    std::vector<ScriptStep> steps;
    std::string text;
    for (int line = 1; std::getline(in, text); ++line) {
        const std::size_t hash = text.find('#');
        if (hash != std::string::npos) text.resize(hash);
        std::istringstream words(text);
        std::vector<std::string> w;
        for (std::string word; words >> word;) w.push_back(word);
        if (w.empty()) continue;
        try {
            steps.push_back(parseLine(w));
            steps.back().line = line;
        } catch (const Error& e) {
            throw Error(path + ":" + std::to_string(line) + ": " + e.what());
        }
    }
    return steps;
}

}  // namespace pv
