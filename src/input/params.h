// The one parameter table: every option of generate, extract, render, convert, info and view, with its type, default,
// range or choices, unit, help and the commands that take it. The CLI's options, the viewer's `set` and printed
// command, and the Python keywords and docstrings are all made from it, so a parameter cannot reach one front end
// and miss another; the ParaView properties are checked against it by a test.
//
// Adding a parameter: give its value a home in Settings (input/settings.h) with its default as the initializer,
// add one entry in input/param_table.cpp, and it appears in `pvcast CMD --help`, in the viewer's `set`, in the
// printed `pvcast render` command and as a Python keyword (its name with '_' for '-').
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "input/settings.h"

namespace pv {

// The commands a parameter belongs to (bits).
enum ParamCommand : unsigned {
    kCmdGenerate = 1u << 0,
    kCmdExtract = 1u << 1,
    kCmdRender = 1u << 2,
    kCmdView = 1u << 3,
    kCmdConvert = 1u << 4,
    kCmdInfo = 1u << 5,
};

// Where a value lives, which decides where it may change: a Frame parameter changes from one frame to the next (the
// viewer's `set`, Python's Renderer.render), the others are fixed once the data is open.
enum class ParamGroup { Input, Frame, Lines, Convert, Renderer, Run };

// The front ends that take it (bits): the CLI (and so the viewer's `set`), Python.
enum ParamFront : unsigned { kFrontCli = 1u << 0, kFrontPython = 1u << 1, kFrontBoth = kFrontCli | kFrontPython };

enum class ParamType {
    Flag,    // no value: given or not
    Int,     // integers in [lo, hi]
    Number,  // finite doubles in the range
    Text,    // any text (a name, a path)
    Choice,  // one of `choices`
    Vec3,    // three numbers, each in the range
    Dims3,   // three integers in [lo, hi]
    Pair,    // two finite numbers LO < HI
};

// How a message names a parameter: as the CLI spells it ("--min-strength") or as a Python keyword ("min_strength").
enum class ParamSpelling { Cli, Python };

// A bad value; its text says what is wrong without naming the parameter ("must be a number >= 0, got nan"):
// applyParams puts the front end's spelling of the name in front.
struct ParamError : Error {
    using Error::Error;
};

struct Param {
    std::string name;                  // the CLI's spelling without "--"
    char shortName = 0;                // a one-letter alias (-q), or 0
    ParamType type = ParamType::Number;
    std::string metavar;               // what the help shows for the values: "NX NY NZ", "S", "MiB"
    std::vector<std::string> choices;  // Choice: the spellings it takes
    double lo = 0, hi = 0;             // Int, Number, Vec3, Dims: each value's range
    bool loOpen = false, hiOpen = false;
    std::string unit;                  // "world units", "voxels", "MiB"; empty: none or said in the help
    std::string help;
    std::string defaultNote;           // what the default means where its value alone would not say ("one voxel")
    unsigned commands = 0;             // ParamCommand bits
    ParamGroup group = ParamGroup::Frame;
    unsigned fronts = kFrontBoth;
    bool viewerSettable = true;        // Frame parameters only; the window, not `set`, decides the frame's size
    // An Input parameter the viewer still changes (its `set` and panel): the fields are recomputed in the background
    // and swapped in when ready (the observer's radius; a container's fields stay as converted).
    bool liveInput = false;
    // A Frame parameter that is also given when the data opens: a time picks a series' step per frame, but it is the
    // tornado's parameter when the field is made (Python's Renderer takes it, and Renderer.render; the viewer moves it
    // with its time bar, not `set`).
    bool opensWith = false;
    std::vector<std::string> excludes; // parameters that may not be given with this one
    std::vector<std::string> example;  // a valid value other than the default (tests, docs)
    // Parses and checks the values and stores them (throws ParamError).
    std::function<void(Settings&, const std::vector<std::string>&)> set;
    // The value as the CLI spells it; nullopt where it is unset (a flag not given, an optional value not set).
    std::function<std::optional<std::vector<std::string>>(const Settings&)> get;

    int arity() const;                   // values after the flag
    std::string cliName() const { return "--" + name; }
    std::string pythonName() const;      // '-' becomes '_'
    std::string spelled(ParamSpelling s) const { return s == ParamSpelling::Cli ? cliName() : pythonName(); }
    std::string defaultText() const;     // the default as help and docstrings show it
    std::string rangeText() const;       // "a number >= 0", "an integer from 1 to 100", "one of none, mask, hdda"
    std::string helpText() const;        // help, unit and default in one line
};

// Every parameter, in the order help texts list them.
const std::vector<Param>& paramTable();

// The parameter named `name` (CLI spelling without "--", or a Python keyword); null when there is none.
const Param* findParam(const std::string& name);
const Param* findPythonParam(const std::string& name);

// Whether p belongs to one of `commands` and to front end `front`.
inline bool takes(const Param& p, unsigned commands, unsigned front) {
    return (p.commands & commands) && (p.fronts & front);
}

struct GivenParam {
    const Param* param = nullptr;
    std::vector<std::string> values;
};

// Sets every given parameter, then checks the rules between parameters (what one excludes, --filter off against
// --skip). Throws pv::Error whose text starts with the parameter's spelling: "--min-strength: must be ...".
void applyParams(Settings& s, const std::vector<GivenParam>& given, ParamSpelling spelling);

// The viewer's `set`: words as render takes them ("--min-swirl", "0.5", "--dvr", "on"), applied to s. Only Frame
// parameters that `command` takes, and for kCmdView the liveInput ones, may change there; any other is refused by
// name. Throws pv::Error.
void applyFlagWords(Settings& s, const std::vector<std::string>& words, unsigned command);

// The parameters of `command` (CLI front end) whose value in s differs from the default, as command-line words in
// table order: what reproduces s on a command line. `groups` limits them (empty: all but Run).
std::vector<std::string> changedFlagWords(const Settings& s, unsigned command);

// The table as Markdown, one section per command (docs/parameters.md is this text; a test keeps it so).
std::string parametersMarkdown();

// A number as the CLI spells it: the shortest decimal that reads back as the same double.
std::string numberText(double x);

}  // namespace pv
