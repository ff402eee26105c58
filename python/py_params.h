// Python keywords from the parameter table: each function takes the table's parameters of its command as keywords
// (the CLI's flags with '_' for '-'), converted to the CLI's words and checked by the same code and messages.
#pragma once
#include <pybind11/pybind11.h>

#include <string>

#include "input/params.h"

namespace pvpy {

namespace py = pybind11;

// Which of a command's parameters a function takes.
enum class KeywordSet {
    All,      // every parameter of the command
    Session,  // all but the frame's: what a Renderer is opened with
    Frame,    // the frame's only: Renderer.render
};

// Sets the keywords on s for `command` (a pv::ParamCommand bit). A keyword the function does not take raises
// TypeError naming the ones it does; a bad value raises pvcast.Error ("min_strength: must be a number >= 0, got -1").
void applyKeywords(pv::Settings& s, const py::kwargs& kw, unsigned command, KeywordSet set, const char* function);

// The keywords' part of a function's docstring: name, type, default and help of each, in table order.
std::string keywordDoc(unsigned command, KeywordSet set);

// Whether a parameter is in the set (tests and the docstrings use the same rule).
bool inKeywordSet(const pv::Param& p, unsigned command, KeywordSet set);

}  // namespace pvpy
