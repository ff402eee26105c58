// The subcommands' CLI11 definitions, made from the parameter table, and their conversion into a Command.
#include "cli/command_line.h"

#include "core/error.h"
#include "core/generators.h"
#include "core/output_formats.h"

namespace pv {

namespace {

// Help shows each option's values by their names ("--dims NX NY NZ"), not CLI11's "FLOAT x 3".
class Formatter : public CLI::Formatter {
public:
    std::string make_option_opts(const CLI::Option* opt) const override {
        std::string s;
        if (opt->get_type_size() != 0 && !opt->get_type_name().empty()) s += " " + opt->get_type_name();
        if (opt->get_required()) s += " REQUIRED";
        return s;
    }
};

std::string metavarOf(const Param& p) {
    if (!p.metavar.empty()) return p.metavar;
    switch (p.type) {
        case ParamType::Choice: {
            std::string s;
            for (const std::string& c : p.choices) s += (s.empty() ? "" : "|") + c;
            return s;
        }
        case ParamType::Int: return "N";
        case ParamType::Text: return "TEXT";
        default: return "X";
    }
}

// The subcommand argv names, if it names an unknown one: CLI11 would only say "A subcommand is required".
void checkSubcommand(CLI::App& app, int argc, const char* const* argv) {
    if (argc < 2 || argv[1][0] == '-') return;
    for (const CLI::App* sub : app.get_subcommands({}))
        if (sub->get_name() == argv[1]) return;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + sub->get_name();
    throw CLI::ParseError("unknown subcommand '" + std::string(argv[1]) + "' (pvcast knows " + names + ")",
                          CLI::ExitCodes::ExtrasError);
}

std::string inputHelp(bool containers) {
    std::string names;
    for (const auto& g : generators()) names += (names.empty() ? "" : ", ") + g.name;
    return "a data set (" + names + ") or a file: " + (containers ? ".pvb, " : "") +
           ".nhdr/.nrrd, .vtk, .vti, .vdb, Gerris OutputLocation text, or raw (with --dims)";
}

}  // namespace

CommandLine::Subcommand& CommandLine::add(const char* name, const char* description, Command::Kind kind,
                                          unsigned command) {
    Subcommand s;
    s.app = app_.add_subcommand(name, description);
    s.kind = kind;
    if (kind == Command::Generate) {
        s.app->add_option("name", cmd_.in.input, "data set name")->required()->type_name("NAME");
    } else {
        s.app->add_option("input", cmd_.in.input, inputHelp(kind != Command::Convert))->type_name("INPUT");
    }
    for (const Param& p : paramTable()) {
        if (!takes(p, command, kFrontCli)) continue;
        const std::string names = (p.shortName ? std::string("-") + p.shortName + "," : std::string()) + p.cliName();
        CLI::Option* o = p.type == ParamType::Flag
                             ? s.app->add_flag(names)
                             : s.app->add_option(names)->expected(p.arity())->type_name(metavarOf(p));
        o->description(p.helpText());
        s.options.push_back({o, &p});
    }
    subs_.push_back(std::move(s));
    return subs_.back();
}

CommandLine::CommandLine() : app_("pvcast: parallel-vectors lines (vortex corelines, bifurcation lines) of flow fields") {
    app_.formatter(std::make_shared<Formatter>());
    app_.require_subcommand(1);
    app_.set_version_flag("--version", PV_VERSION);
    subs_.reserve(6);
    // -o's help names what core/output_formats.h lets each subcommand write.
    auto output = [&](CLI::App* app, const char* command) {
        return app->add_option("-o,--output", cmd_.output, "output: " + outputFilesText(command))->type_name("FILE");
    };
    output(add("generate", "write an analytic data set to a file (.nhdr, .nrrd, .raw or .vti)", Command::Generate,
               kCmdGenerate).app, "generate")->required();
    output(add("extract", "extract PV lines by subdivision into VTK polydata (legacy or XML)", Command::Extract,
               kCmdExtract).app, "extract")->required();
    output(add("convert", "convert a field into a sparse .pvb brick container (with --series: an index naming one "
                          "container per snapshot, in NAME.steps/), or its velocity into a dense NRRD",
               Command::Convert, kCmdConvert).app,
           "convert")->required();
    add("info", "describe an input field or a .pvb container", Command::Info, kCmdInfo);
    output(add("render", "ray cast the PV lines as tubes into a PNG", Command::Render, kCmdRender).app, "render");
    add("view", "explore the PV lines in a window: orbit, zoom and change parameters live (takes every render "
                "option but -o)",
        Command::View, kCmdView);
}

Command CommandLine::parse(int argc, const char* const* argv) {
    checkSubcommand(app_, argc, argv);
    cmd_ = Command{};
    app_.parse(argc, argv);
    Command c = cmd_;
    const Subcommand* sub = nullptr;
    for (const Subcommand& s : subs_)
        if (s.app->parsed()) sub = &s;
    if (!sub) throw CLI::RequiredError("a subcommand");
    c.kind = sub->kind;
    std::vector<GivenParam> given;
    for (const auto& [option, param] : sub->options) {
        if (option->count() == 0) continue;
        given.push_back({param, param->type == ParamType::Flag ? std::vector<std::string>{} : option->results()});
    }
    try {
        applyParams(c, given, ParamSpelling::Cli);
    } catch (const Error& e) {
        throw CLI::ValidationError(e.what(), CLI::ExitCodes::ValidationError);
    }
    // input and -o are required everywhere except for `render --list-devices` (and view needs no -o).
    const bool listing = (c.kind == Command::Render || c.kind == Command::View) && c.listDevices;
    if (c.kind != Command::Generate && c.in.input.empty() && !listing) throw CLI::RequiredError("input");
    if (c.kind == Command::Render && c.output.empty() && !listing) throw CLI::RequiredError("--output");
    c.render.quiet = c.quiet;
    return c;
}

}  // namespace pv
