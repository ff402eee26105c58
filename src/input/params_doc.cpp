// The parameter table written out as Markdown: what docs/parameters.md holds.
#include "input/params.h"

namespace pv {

namespace {

std::string cell(std::string s) {
    std::string out;
    for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
}

}  // namespace

std::string parametersMarkdown() {
    const std::pair<unsigned, const char*> commands[] = {
        {kCmdRender, "render"},   {kCmdView, "view"}, {kCmdExtract, "extract"},
        {kCmdConvert, "convert"}, {kCmdInfo, "info"}, {kCmdGenerate, "generate"}};
    std::string md =
        "# pvcast's parameters\n\n"
        "Generated from the parameter table (`src/input/param_table.cpp`) by `PV_UPDATE_DOCS=1 build/bin/pvcast-tests "
        "\"[docs]\"`; a test fails when this file and the table differ. Every front end takes these: the CLI as "
        "flags, the viewer's `set` the frame's (marked *live*), Python as keywords (the flag without `--`, `_` for `-`; "
        "`pvcast.parameters()` lists them), ParaView's PVLines and .pvb reader the line parameters as properties "
        "(CamelCase: `MinStrength`).\n";
    for (const auto& [bit, name] : commands) {
        md += "\n## `pvcast " + std::string(name) + "`\n\n| Flag | Values | Default | Python | Meaning |\n|---|---|---|---|---|\n";
        for (const Param& p : paramTable()) {
            if (!takes(p, bit, kFrontCli) && !takes(p, bit, kFrontPython)) continue;
            std::string flag = "`" + p.cliName() + "`";
            if (p.shortName) flag = "`-" + std::string(1, p.shortName) + "`, " + flag;
            if (!(p.fronts & kFrontCli)) flag = "(Python only)";
            const std::string values = p.type == ParamType::Flag ? "" : "`" + (p.metavar.empty() ? p.rangeText() : p.metavar) + "`";
            std::string meaning = p.help;
            if (p.type != ParamType::Flag && p.type != ParamType::Text) meaning += "; " + p.rangeText();
            if (p.viewerSettable && (bit & (kCmdView | kCmdRender))) meaning += " (*live*)";
            if (p.liveInput && bit == kCmdView) meaning += " (*live*: recomputed in the background)";
            md += "| " + cell(flag) + " | " + cell(values) + " | " + cell(p.defaultText()) + " | " +
                  ((p.fronts & kFrontPython) ? "`" + p.pythonName() + "`" : std::string("–")) + " | " + cell(meaning) +
                  " |\n";
        }
    }
    return md;
}

}  // namespace pv
