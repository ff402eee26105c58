// Looking parameters up, applying given values with the rules between parameters, and spelling settings back as flags.
#include "input/params.h"

#include <algorithm>

namespace pv {

namespace {

bool givenByName(const std::vector<GivenParam>& given, const std::string& name) {
    return std::any_of(given.begin(), given.end(), [&](const GivenParam& g) { return g.param->name == name; });
}

std::string spelledName(const std::string& name, ParamSpelling s) {
    const Param* p = findParam(name);
    return p ? p->spelled(s) : name;
}

}  // namespace

const Param* findParam(const std::string& name) {
    for (const Param& p : paramTable())
        if (p.name == name) return &p;
    return nullptr;
}

const Param* findPythonParam(const std::string& name) {
    for (const Param& p : paramTable())
        if ((p.fronts & kFrontPython) && p.pythonName() == name) return &p;
    return nullptr;
}

void applyParams(Settings& s, const std::vector<GivenParam>& given, ParamSpelling spelling) {
    for (const GivenParam& g : given)
        for (const std::string& other : g.param->excludes)
            if (givenByName(given, other))
                throw Error(g.param->spelled(spelling) + " excludes " + spelledName(other, spelling));
    for (const GivenParam& g : given) {
        const Param& p = *g.param;
        const std::size_t n = std::size_t(p.arity());
        if (g.values.size() != n)
            throw Error(p.spelled(spelling) + ": needs " + std::to_string(n) + (n == 1 ? " value" : " values") +
                        (p.metavar.empty() ? "" : " (" + p.metavar + ")") + ", got " + std::to_string(g.values.size()));
        try {
            p.set(s, g.values);
        } catch (const ParamError& e) {
            throw Error(p.spelled(spelling) + ": " + e.what());
        }
    }
    // --filter off is --skip none (the paper's "w/o filter"); with another --skip it says two things at once.
    if (s.filterOff) {
        s.filterOff = false;
        if (givenByName(given, "skip") && s.render.skip != pvk::PV_SKIP_NONE)
            throw Error(spelledName("filter", spelling) + ": off contradicts " + spelledName("skip", spelling) + " " +
                        skipName(s.render.skip));
        s.render.skip = pvk::PV_SKIP_NONE;
    }
}

void applyFlagWords(Settings& s, const std::vector<std::string>& words, unsigned command) {
    std::vector<GivenParam> given;
    for (std::size_t i = 0; i < words.size();) {
        std::string word = words[i++];
        std::vector<std::string> values;
        const std::size_t eq = word.find('=');
        if (word.rfind("--", 0) == 0 && eq != std::string::npos) {  // --name=value, as CLI11 takes it
            values.push_back(word.substr(eq + 1));
            word.resize(eq);
        }
        const Param* p = word.rfind("--", 0) == 0 ? findParam(word.substr(2)) : nullptr;
        if (!p || !takes(*p, command, kFrontCli))
            throw Error("unknown flag '" + word.substr(0, 40) + "' (flags are render's, such as --min-swirl 0.5)");
        if (!p->viewerSettable && !(p->liveInput && command == kCmdView))
            throw Error(word + (p->name == "width" || p->name == "height"
                                    ? " follows the window; resize the window instead"
                                : p->name == "time"
                                    ? " moves with a series' time bar ([ and ], space; a script's time T and play N); "
                                      "a data set's is fixed when the view opens"
                                    : " is fixed when the view opens; give it on pvcast view's command line"));
        const std::size_t n = std::size_t(p->arity());
        while (values.size() < n && i < words.size()) values.push_back(words[i++]);
        given.push_back({p, values});
    }
    applyParams(s, given, ParamSpelling::Cli);
}

std::vector<std::string> changedFlagWords(const Settings& s, unsigned command) {
    const Settings defaults;
    std::vector<std::string> words;
    for (const Param& p : paramTable()) {
        if (!takes(p, command, kFrontCli) || p.group == ParamGroup::Run) continue;
        const std::optional<std::vector<std::string>> v = p.get(s);
        if (!v || v == p.get(defaults)) continue;
        words.push_back(p.cliName());
        words.insert(words.end(), v->begin(), v->end());
    }
    return words;
}

}  // namespace pv
