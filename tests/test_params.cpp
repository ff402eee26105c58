// The parameter table: every entry complete and round-tripping, one message per bad value, the viewer's `set` and the
// printed command made from it, and the CLI's subcommands and ParaView's properties agreeing with it.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "cli/command_line.h"
#include "cli_run.h"
#include "input/params.h"

using Catch::Matchers::Contains;
using Catch::Matchers::Equals;

namespace {

pv::Settings applied(const std::string& name, const std::vector<std::string>& values,
                     pv::ParamSpelling spelling = pv::ParamSpelling::Cli) {
    pv::Settings s;
    const pv::Param* p = pv::findParam(name);
    REQUIRE(p);
    pv::applyParams(s, {{p, values}}, spelling);
    return s;
}

std::string errorOf(const std::string& name, const std::vector<std::string>& values,
                    pv::ParamSpelling spelling = pv::ParamSpelling::Cli) {
    try {
        applied(name, values, spelling);
    } catch (const pv::Error& e) {
        return e.what();
    }
    return "no error";
}

pv::Command parse(std::vector<std::string> words) {
    pv::CommandLine cli;
    std::vector<const char*> argv{"pvcast"};
    for (const std::string& w : words) argv.push_back(w.c_str());
    return cli.parse(int(argv.size()), argv.data());
}

const std::vector<std::pair<unsigned, std::string>> kCommands = {
    {pv::kCmdGenerate, "generate"}, {pv::kCmdExtract, "extract"}, {pv::kCmdRender, "render"},
    {pv::kCmdView, "view"},         {pv::kCmdConvert, "convert"}, {pv::kCmdInfo, "info"}};

}  // namespace

TEST_CASE("every parameter has a unique name, help, commands and a working accessor", "[params]") {
    std::set<std::string> cli, python;
    for (const pv::Param& p : pv::paramTable()) {
        INFO(p.name);
        CHECK(cli.insert(p.name).second);
        if (p.fronts & pv::kFrontPython) CHECK(python.insert(p.pythonName()).second);
        CHECK(!p.help.empty());
        CHECK(p.commands != 0);
        CHECK(p.fronts != 0);
        REQUIRE(p.set);
        REQUIRE(p.get);
        if (p.type == pv::ParamType::Choice && p.name != "filter") CHECK(p.get(pv::Settings{}));
        if (p.viewerSettable) CHECK(p.group == pv::ParamGroup::Frame);
    }
}

TEST_CASE("each example value is taken, reads back as given and differs from the default", "[params]") {
    std::size_t withExamples = 0;
    for (const pv::Param& p : pv::paramTable()) {
        if (p.example.empty()) continue;
        INFO(p.name);
        ++withExamples;
        const pv::Settings s = applied(p.name, p.example);
        const auto back = p.get(s);
        REQUIRE(back);
        CHECK(*back == p.example);
        CHECK(back != p.get(pv::Settings{}));
        // And the default reads back into the same settings (where it is a value one may give, not "the data's own").
        const auto d = p.get(pv::Settings{});
        if (d && p.arity() > 0 && p.defaultNote.empty()) CHECK(p.get(applied(p.name, *d)) == d);
    }
    // Every parameter with a value a user picks has an example (flags and file names are tested by their commands).
    for (const pv::Param& p : pv::paramTable())
        if (p.type != pv::ParamType::Flag && p.type != pv::ParamType::Text && p.name != "filter" &&
            p.name != "coarse-stride")
            CHECK((p.example.size() > 0 || p.name == "show"));
    CHECK(withExamples > 30);
}

TEST_CASE("bad values get one message per type, naming the parameter as the front end spells it", "[params]") {
    CHECK_THAT(errorOf("min-strength", {"-1"}), Equals("--min-strength: must be a number >= 0, got -1"));
    CHECK_THAT(errorOf("min-strength", {"nan"}), Equals("--min-strength: must be a number >= 0, got nan"));
    CHECK_THAT(errorOf("min-strength", {"-1"}, pv::ParamSpelling::Python),
               Equals("min_strength: must be a number >= 0, got -1"));
    CHECK_THAT(errorOf("context-max", {"nan"}), Equals("--context-max: must be a number >= 0, got nan"));
    CHECK_THAT(errorOf("radius", {"0"}), Equals("--radius: must be a positive number of world units, got 0"));
    CHECK_THAT(errorOf("radius", {"1e400"}), Equals("--radius: must be a positive number of world units, got 1e400"));
    CHECK_THAT(errorOf("width", {"-1"}), Equals("--width: must be an integer from 1 to 16384 pixels, got -1"));
    CHECK_THAT(errorOf("width", {"1.5"}), Equals("--width: must be an integer from 1 to 16384 pixels, got '1.5'"));
    CHECK_THAT(errorOf("iterations", {"abc"}), Equals("--iterations: must be an integer from 1 to 100, got 'abc'"));
    CHECK_THAT(errorOf("fov", {"x"}), Equals("--fov: must be a positive number up to 180 degrees (exclusive), got 'x'"));
    CHECK_THAT(errorOf("skip", {"some"}), Equals("--skip: must be none, mask or hdda, got 'some'"));
    CHECK_THAT(errorOf("dims", {"8", "8", "0"}), Equals("--dims: must be three positive integers, got 0"));
    CHECK_THAT(errorOf("color-range", {"3", "1"}), Equals("--color-range: must be two finite numbers LO < HI, got 3 1"));
    CHECK_THAT(errorOf("camera-position", {"nan", "0", "0"}),
               Equals("--camera-position: must be three finite numbers of world units, got nan"));
    CHECK_THAT(errorOf("vram-budget", {"1e30"}),
               Equals("--vram-budget: must be a positive number up to 1.07374e+09 MiB, got 1e30"));
    CHECK_THAT(errorOf("coarse-stride", {"3"}), Equals("--coarse-stride: must be 1, 2, 4, 8 or 16, got 3"));
    CHECK_THAT(errorOf("min-swirl", {"1", "2"}), Contains("--min-swirl: needs 1 value"));
    // A long hostile value is cut, so the message stays one short line.
    CHECK(errorOf("fov", {std::string(100000, '9') + "x"}).size() < 120);
    // Subnormal numbers are numbers.
    CHECK(applied("min-swirl", {"5e-324"}).render.minSwirl > 0);
}

TEST_CASE("rules between parameters hold for every front end", "[params]") {
    pv::Settings s;
    const pv::Param* camera = pv::findParam("camera");
    const pv::Param* fov = pv::findParam("fov");
    CHECK_THROWS_WITH(pv::applyParams(s, {{camera, {"x.pvcc"}}, {fov, {"20"}}}, pv::ParamSpelling::Python),
                      Equals("camera excludes fov"));
    const pv::Param* filter = pv::findParam("filter");
    const pv::Param* skip = pv::findParam("skip");
    CHECK_THROWS_WITH(pv::applyParams(s, {{filter, {"off"}}, {skip, {"hdda"}}}, pv::ParamSpelling::Cli),
                      Equals("--filter: off contradicts --skip hdda"));
    pv::Settings t;
    pv::applyParams(t, {{filter, {"off"}}}, pv::ParamSpelling::Cli);
    CHECK(t.render.skip == pvk::PV_SKIP_NONE);
    CHECK_FALSE(t.filterOff);  // a one-time alias: the viewer's next `set --skip hdda` is not refused
}

TEST_CASE("the viewer's set changes frame parameters only and says why it refuses the others", "[params]") {
    pv::Settings s;
    pv::applyFlagWords(s, {"--min-swirl", "0.5", "--dvr=on", "--show", "cores"}, pv::kCmdView);
    CHECK(s.render.minSwirl == 0.5);
    CHECK(s.render.dvr);
    CHECK_FALSE(s.render.showBifurcations);
    CHECK_THROWS_WITH(pv::applyFlagWords(s, {"--dims", "8", "8", "8"}, pv::kCmdView),
                      Contains("--dims is fixed when the view opens"));
    CHECK_THROWS_WITH(pv::applyFlagWords(s, {"--backend", "cpu"}, pv::kCmdView), Contains("--backend is fixed"));
    CHECK_THROWS_WITH(pv::applyFlagWords(s, {"--width", "16384"}, pv::kCmdView), Contains("follows the window"));
    CHECK_THROWS_WITH(pv::applyFlagWords(s, {"--stats-json", "x"}, pv::kCmdView), Contains("unknown flag '--stats-json'"));
    CHECK_THROWS_WITH(pv::applyFlagWords(s, {"0.5"}, pv::kCmdView), Contains("unknown flag '0.5'"));
    CHECK_THROWS_WITH(pv::applyFlagWords(s, {"--min-swirl"}, pv::kCmdView), Contains("--min-swirl: needs 1 value"));
}

TEST_CASE("changed flags reproduce the settings, every render parameter away from its default", "[params]") {
    pv::Settings s;
    std::vector<pv::GivenParam> given;
    for (const pv::Param& p : pv::paramTable())
        if (pv::takes(p, pv::kCmdRender, pv::kFrontCli) && !p.example.empty() && p.group != pv::ParamGroup::Run)
            given.push_back({&p, p.example});
    pv::applyParams(s, given, pv::ParamSpelling::Cli);
    const std::vector<std::string> words = pv::changedFlagWords(s, pv::kCmdRender);
    pv::Settings back;
    std::vector<pv::GivenParam> again;
    for (std::size_t i = 0; i < words.size();) {
        const pv::Param* p = pv::findParam(words[i++].substr(2));
        REQUIRE(p);
        pv::GivenParam g{p, {}};
        for (int k = 0; k < p->arity(); ++k) g.values.push_back(words[i++]);
        again.push_back(g);
    }
    CHECK(again.size() == given.size());
    pv::applyParams(back, again, pv::ParamSpelling::Cli);
    for (const pv::Param& p : pv::paramTable()) {
        INFO(p.name);
        CHECK(p.get(back) == p.get(s));
    }
    CHECK(pv::changedFlagWords(pv::Settings{}, pv::kCmdRender).empty());
}

TEST_CASE("each subcommand takes exactly the table's parameters, as the table parses them", "[params]") {
    for (const auto& [bit, name] : kCommands) {
        for (const pv::Param& p : pv::paramTable()) {
            if (!pv::takes(p, bit, pv::kFrontCli) || p.example.empty()) continue;
            INFO(name << " " << p.name);
            std::vector<std::string> words{name, "stuart", p.cliName()};
            words.insert(words.end(), p.example.begin(), p.example.end());
            if (bit != pv::kCmdInfo && bit != pv::kCmdView) words.insert(words.end(), {"-o", "x"});
            const pv::Command c = parse(words);
            CHECK(p.get(c) == p.example);
        }
        // A parameter of another command is refused.
        for (const pv::Param& p : pv::paramTable()) {
            if (p.commands & bit || !(p.fronts & pv::kFrontCli) || p.example.empty()) continue;
            std::vector<std::string> words{name, "stuart", p.cliName()};
            words.insert(words.end(), p.example.begin(), p.example.end());
            words.insert(words.end(), {"-o", "x"});
            INFO(name << " " << p.name);
            CHECK_THROWS_AS(parse(words), CLI::ParseError);
        }
    }
}

TEST_CASE("help lists every parameter of a subcommand with its values' names and its default", "[params]") {
    pvtest::Scratch s;
    for (const auto& [bit, name] : kCommands) {
        const pvtest::Run r = pvtest::pvcast(s, name + " --help");
        REQUIRE(r.status == 0);
        for (const pv::Param& p : pv::paramTable()) {
            if (!pv::takes(p, bit, pv::kFrontCli)) continue;
            INFO(name << " " << p.name << "\n" << r.out);
            CHECK(r.out.find(p.cliName() + (p.arity() ? " " + (p.metavar.empty() ? std::string() : p.metavar) : "")) !=
                  std::string::npos);
            const std::string d = p.defaultText();
            if (!d.empty() && p.type != pv::ParamType::Flag) CHECK(r.out.find("default: " + d) != std::string::npos);
        }
    }
    CHECK(pvtest::pvcast(s, "render --help").out.find("x 3") == std::string::npos);  // not CLI11's "FLOAT x 3"
}

TEST_CASE("the ParaView plugin's properties have the table's defaults and ranges", "[params]") {
    std::ifstream f(std::string(PV_SOURCE_DIR) + "/paraview/plugin/PVCast.xml");
    REQUIRE(f);
    std::stringstream text;
    text << f.rdbuf();
    const std::string xml = text.str();
    // Each property element: its name, default and (for numbers) the minimum of its range domain.
    const std::regex property(R"re(<(Double|String|Int)VectorProperty\s+name="(\w+)"[^>]*?default_values="([^"]*)"[^>]*>)re");
    std::size_t checked = 0;
    for (auto m = std::sregex_iterator(xml.begin(), xml.end(), property); m != std::sregex_iterator(); ++m) {
        const std::string name = (*m)[2], value = (*m)[3];
        // ParaView's CamelCase name is the table's kebab-case one: MinStrength is min-strength.
        std::string kebab;
        for (char c : name) {
            if (std::isupper(static_cast<unsigned char>(c)) && !kebab.empty()) kebab += '-';
            kebab += char(std::tolower(static_cast<unsigned char>(c)));
        }
        const pv::Param* p = pv::findParam(kebab);
        if (!p) continue;  // ParaView's own (SlabCells, Vectors)
        INFO(name);
        ++checked;
        if (p->type == pv::ParamType::Number) {
            const double d = std::stod(value);
            // A container's reader keeps the table's "the container's own" (-1); a filter on plain image data has no
            // container, so it starts from the default criterion.
            const auto dflt = p->get(pv::Settings{});
            REQUIRE(dflt);
            const double table = std::stod((*dflt)[0]);
            CHECK((d == table || (p->name == "min-strength" && d == pv::kDefaultMinStrength)));
            const std::size_t end = xml.find("</", std::size_t(m->position()));
            const std::string body = xml.substr(std::size_t(m->position()), end - std::size_t(m->position()));
            std::smatch range;
            if (std::regex_search(body, range, std::regex(R"re(RangeDomain name="range" min="([^"]*)")re")))
                CHECK(std::stod(range[1]) >= p->lo);
        } else if (p->type == pv::ParamType::Flag) {  // a boolean property: 0 for a flag not given
            CHECK(value == (p->get(pv::Settings{}) ? "1" : "0"));
        } else {  // text: an unset one (MaskArray) is the empty string
            const auto dflt = p->get(pv::Settings{});
            CHECK((dflt ? (*dflt)[0] : std::string()) == value);
            if (p->type == pv::ParamType::Choice) {  // ParaView's list offers the table's choices, in its order
                const std::size_t end = xml.find("</StringVectorProperty>", std::size_t(m->position()));
                const std::string body = xml.substr(std::size_t(m->position()), end - std::size_t(m->position()));
                std::vector<std::string> offered;
                const std::regex entry(R"re(<String value="([^"]*)"/>)re");
                for (auto e = std::sregex_iterator(body.begin(), body.end(), entry); e != std::sregex_iterator(); ++e)
                    offered.push_back((*e)[1]);
                CHECK(offered == p->choices);
            }
        }
    }
    CHECK(checked >= 3);
}

TEST_CASE("docs/parameters.md is the parameter table", "[params][docs]") {
    const std::string path = std::string(PV_SOURCE_DIR) + "/docs/parameters.md";
    const std::string md = pv::parametersMarkdown();
    if (std::getenv("PV_UPDATE_DOCS")) std::ofstream(path, std::ios::binary) << md;
    std::ifstream f(path, std::ios::binary);
    std::stringstream text;
    text << f.rdbuf();
    INFO("regenerate it: PV_UPDATE_DOCS=1 build/bin/pvcast-tests \"[docs]\"");
    CHECK(text.str() == md);
}
