// Python values to the CLI's words: numbers spelled exactly, sequences as their items, bools as flags or on/off.
#include "py_params.h"

#include <pybind11/stl.h>


namespace pvpy {

namespace {

std::string typeName(const py::handle& o) { return py::str(py::type::handle_of(o).attr("__name__")); }

[[noreturn]] void refuse(const pv::Param& p, const std::string& expected, const py::handle& value) {
    std::string shown = py::repr(value);
    if (shown.size() > 40) shown = shown.substr(0, 40) + "...";
    throw pv::Error(p.pythonName() + ": must be " + expected + ", got " + shown + " (" + typeName(value) + ")");
}

bool isBool(const py::handle& o) { return py::isinstance<py::bool_>(o) || typeName(o) == "bool_"; }

// One number as the CLI would spell it: integers exactly (any size; the table refuses what does not fit), floats
// as the shortest decimal that reads back as the same double.
std::string numberWord(const pv::Param& p, const py::handle& o, bool integral, const std::string& expected) {
    if (isBool(o) || py::isinstance<py::str>(o)) refuse(p, expected, o);
    if (integral) {
        PyObject* index = PyNumber_Index(o.ptr());  // int and NumPy integers; floats refuse it
        if (!index) {
            PyErr_Clear();
            refuse(p, expected, o);
        }
        return py::str(py::reinterpret_steal<py::object>(index));
    }
    PyObject* f = PyNumber_Float(o.ptr());
    if (!f) {
        PyErr_Clear();
        refuse(p, expected, o);
    }
    return pv::numberText(PyFloat_AsDouble(py::reinterpret_steal<py::object>(f).ptr()));
}

// The words a keyword's value stands for; false when the value means "not given" (None, or False for a flag).
bool wordsOf(const pv::Param& p, const py::handle& o, std::vector<std::string>& words) {
    if (o.is_none()) return false;
    const std::string expected = p.rangeText();
    switch (p.type) {
        case pv::ParamType::Flag:
            if (!isBool(o)) refuse(p, "True or False", o);
            return o.cast<bool>();
        case pv::ParamType::Choice:
            if (isBool(o) && p.choices.size() == 2 && p.choices[0] == "off" && p.choices[1] == "on") {
                words.push_back(o.cast<bool>() ? "on" : "off");
                return true;
            }
            if (!py::isinstance<py::str>(o)) refuse(p, expected, o);
            words.push_back(o.cast<std::string>());
            return true;
        case pv::ParamType::Text:
            if (py::hasattr(o, "__fspath__")) {
                words.push_back(py::str(o.attr("__fspath__")()));
                return true;
            }
            if (!py::isinstance<py::str>(o)) refuse(p, "a string", o);
            words.push_back(o.cast<std::string>());
            return true;
        case pv::ParamType::Int:
        case pv::ParamType::Number:
            words.push_back(numberWord(p, o, p.type == pv::ParamType::Int, expected));
            return true;
        case pv::ParamType::Vec3:
        case pv::ParamType::Dims3:
        case pv::ParamType::Pair: {
            const std::size_t n = std::size_t(p.arity());
            const std::string what = p.type == pv::ParamType::Pair ? expected : expected + " (" + p.metavar + ")";
            if (py::isinstance<py::str>(o) || !py::isinstance<py::sequence>(o)) refuse(p, what, o);
            const py::sequence seq = py::reinterpret_borrow<py::sequence>(o);
            if (py::len(seq) != n) refuse(p, what, o);
            for (std::size_t i = 0; i < n; ++i)
                words.push_back(numberWord(p, seq[i], p.type == pv::ParamType::Dims3, what));
            return true;
        }
    }
    return false;
}

}  // namespace

bool inKeywordSet(const pv::Param& p, unsigned command, KeywordSet set) {
    if (!pv::takes(p, command, pv::kFrontPython)) return false;
    const bool frame = p.group == pv::ParamGroup::Frame;
    return set == KeywordSet::All || (set == KeywordSet::Frame) == frame || (set == KeywordSet::Session && p.opensWith);
}

void applyKeywords(pv::Settings& s, const py::kwargs& kw, unsigned command, KeywordSet set, const char* function) {
    std::vector<pv::GivenParam> given;
    for (const auto& item : kw) {
        const std::string name = py::str(item.first);
        const pv::Param* p = pv::findPythonParam(name);
        if (!p || !inKeywordSet(*p, command, set)) {
            std::string names;
            for (const pv::Param& q : pv::paramTable())
                if (inKeywordSet(q, command, set)) names += (names.empty() ? "" : ", ") + q.pythonName();
            throw py::type_error(std::string(function) + "() got an unexpected keyword argument '" + name.substr(0, 40) +
                                 "'; it takes " + names);
        }
        std::vector<std::string> words;
        if (wordsOf(*p, item.second, words)) given.push_back({p, words});
    }
    pv::applyParams(s, given, pv::ParamSpelling::Python);
}

std::string keywordDoc(unsigned command, KeywordSet set) {
    std::string doc;
    for (const pv::Param& p : pv::paramTable()) {
        if (!inKeywordSet(p, command, set)) continue;
        std::string type;
        switch (p.type) {
            case pv::ParamType::Flag: type = "bool"; break;
            case pv::ParamType::Int: type = "int"; break;
            case pv::ParamType::Number: type = "float"; break;
            case pv::ParamType::Text: type = "str"; break;
            case pv::ParamType::Choice: type = p.choices[0] == "off" ? "bool" : "str: " + p.rangeText(); break;
            case pv::ParamType::Vec3: type = "(x, y, z)"; break;
            case pv::ParamType::Dims3: type = "(nx, ny, nz)"; break;
            case pv::ParamType::Pair: type = "(lo, hi)"; break;
        }
        if (!p.unit.empty()) type += ", " + p.unit;
        doc += "  " + p.pythonName() + " (" + type + "): " + p.helpText() + "\n";
    }
    return doc;
}

void defineParameters(py::module_& m) {
    m.def(
        "parameters",
        [] {
            const std::pair<unsigned, const char*> commands[] = {
                {pv::kCmdGenerate, "generate"}, {pv::kCmdExtract, "extract"}, {pv::kCmdRender, "render"},
                {pv::kCmdView, "view"},         {pv::kCmdConvert, "convert"}, {pv::kCmdInfo, "info"}};
            py::list out;
            for (const pv::Param& p : pv::paramTable()) {
                if (!(p.fronts & pv::kFrontPython)) continue;
                py::dict d;
                d["name"] = p.pythonName();
                const char* types[] = {"flag", "int", "float", "str", "choice", "vec3", "dims", "pair"};
                d["type"] = types[int(p.type)];
                d["flag"] = p.cliName();
                d["help"] = p.help;
                d["default"] = p.defaultText();
                d["range"] = p.rangeText();
                d["unit"] = p.unit;
                d["frame"] = p.group == pv::ParamGroup::Frame;
                py::list cmds;
                for (const auto& [bit, name] : commands)
                    if (p.commands & bit) cmds.append(name);
                d["commands"] = cmds;
                d["example"] = p.example;
                out.append(d);
            }
            return out;
        },
        "The parameters the functions take as keywords (the parameter table pvcast's CLI is made from): name, "
        "flag, help, default, range, unit, frame (Renderer.render takes it), commands, example (CLI words).");
}

}  // namespace pvpy
