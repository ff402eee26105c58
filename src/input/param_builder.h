// Builds the entries of the parameter table: a parameter's type, range and accessor in one chained expression, with
// the parsing and the messages shared by every parameter of a type.
#pragma once
#include <array>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "input/params.h"

namespace pv {

// Parses one value as the CLI spells it; throws ParamError ("must be a number, got 'x'").
double parseNumberText(const std::string& text);
long long parseIntegerText(const std::string& text);

class ParamBuilder {
public:
    ParamBuilder(std::string name, unsigned commands, ParamGroup group);

    // The value's type and where it lives. Each accessor returns the member of Settings the parameter sets.
    ParamBuilder& number(double& (*ref)(Settings&));
    ParamBuilder& integer(int& (*ref)(Settings&));
    ParamBuilder& text(std::string& (*ref)(Settings&));
    ParamBuilder& flag(bool& (*ref)(Settings&));
    ParamBuilder& vec3(Vec3d& (*ref)(Settings&));
    ParamBuilder& optionalVec3(std::optional<Vec3d>& (*ref)(Settings&));
    ParamBuilder& dims(Dims& (*ref)(Settings&));
    ParamBuilder& optionalPair(std::optional<std::array<double, 2>>& (*ref)(Settings&));
    // One of `names`, stored as its index (the kernel's ids are the indices), as a bool (index 1 is true) or as text.
    ParamBuilder& choiceIndex(int& (*ref)(Settings&), std::vector<std::string> names);
    ParamBuilder& choiceBool(bool& (*ref)(Settings&), std::vector<std::string> names);
    ParamBuilder& choiceText(std::string& (*ref)(Settings&), std::vector<std::string> names);
    // A type of its own: one value parsed by `set`, spelled by `get`.
    ParamBuilder& custom(ParamType type, std::function<void(Settings&, const std::vector<std::string>&)> set,
                         std::function<std::optional<std::vector<std::string>>(const Settings&)> get);

    // Each value's range (numbers, integers and the components of vectors and dims).
    ParamBuilder& range(double lo, double hi, bool loOpen = false, bool hiOpen = false);
    ParamBuilder& atLeast(double lo) { return range(lo, kInf); }
    ParamBuilder& above(double lo) { return range(lo, kInf, true); }

    ParamBuilder& metavar(std::string m) { p_.metavar = std::move(m); return *this; }
    ParamBuilder& unit(std::string u) { p_.unit = std::move(u); return *this; }
    ParamBuilder& help(std::string h) { p_.help = std::move(h); return *this; }
    ParamBuilder& defaultNote(std::string n) { p_.defaultNote = std::move(n); return *this; }
    ParamBuilder& shortName(char c) { p_.shortName = c; return *this; }
    ParamBuilder& fronts(unsigned f) { p_.fronts = f; return *this; }
    ParamBuilder& notInViewerSet() { p_.viewerSettable = false; return *this; }
    ParamBuilder& liveInViewer() { p_.liveInput = true; return *this; }
    ParamBuilder& opensWith() { p_.opensWith = true; return *this; }
    ParamBuilder& excludes(std::vector<std::string> names) { p_.excludes = std::move(names); return *this; }
    ParamBuilder& example(std::vector<std::string> values) { p_.example = std::move(values); return *this; }

    operator Param() const;

    static constexpr double kInf = std::numeric_limits<double>::infinity();

private:
    // What the type methods record: how parsed values reach Settings and come back. operator Param() wraps them in
    // the parsing and range checks of the final range, which may be given after the type.
    using Nums = std::vector<double>;
    std::function<void(Settings&, const Nums&)> storeNums_;
    std::function<std::optional<Nums>(const Settings&)> loadNums_;
    std::function<void(Settings&, std::size_t)> storeIndex_;
    std::function<std::size_t(const Settings&)> loadIndex_;
    bool integral_ = false;
    Param p_;
};

}  // namespace pv
