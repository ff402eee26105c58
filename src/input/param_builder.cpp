// The parameter builder: value parsing, range checks and their messages, the same for every parameter of a type.
#include "input/param_builder.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/printable.h"
#include "render/exact_decimal.h"

namespace pv {

namespace {

// A value quoted in a message: cut, so a hostile 10 MB argument gives a one-line message.
std::string quoted(const std::string& text) {
    constexpr std::size_t kMax = 40;
    return text.size() <= kMax ? "'" + text + "'" : "'" + text.substr(0, kMax) + "...'";
}

// "a, b or c"
std::string alternatives(const std::vector<std::string>& names) {
    std::string s;
    for (std::size_t i = 0; i < names.size(); ++i)
        s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
    return s;
}

}  // namespace

double parseNumberText(const std::string& text) {
    const char* b = text.c_str();
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(b, &end);
    // Leading blanks would be accepted by strtod but never by a shell word; an empty or partial parse is no number.
    // ERANGE on underflow still gives the nearest double (5e-324 stays 5e-324); overflow gives inf, refused later.
    if (text.empty() || end != b + text.size() || std::isspace(static_cast<unsigned char>(text[0])))
        throw ParamError("must be a number, got " + quoted(text));
    return x;
}

long long parseIntegerText(const std::string& text) {
    const char* b = text.c_str();
    char* end = nullptr;
    errno = 0;
    const long long x = std::strtoll(b, &end, 10);
    if (text.empty() || end != b + text.size() || std::isspace(static_cast<unsigned char>(text[0])) || errno == ERANGE)
        throw ParamError("must be an integer, got " + quoted(text));
    return x;
}

std::string numberText(double x) { return exactDecimal(x); }

int Param::arity() const {
    switch (type) {
        case ParamType::Flag: return 0;
        case ParamType::Vec3:
        case ParamType::Dims3: return 3;
        case ParamType::Pair: return 2;
        default: return 1;
    }
}

std::string Param::pythonName() const {
    std::string s = name;
    for (char& c : s)
        if (c == '-') c = '_';
    return s;
}

std::string Param::rangeText() const {
    if (type == ParamType::Choice) return alternatives(choices);
    if (type == ParamType::Pair) return "two finite numbers LO < HI";
    if (type == ParamType::Text || type == ParamType::Flag) return "text";
    const bool integral = type == ParamType::Int || type == ParamType::Dims3;
    const bool three = type == ParamType::Vec3 || type == ParamType::Dims3;
    const std::string noun = integral ? (three ? "integers" : "integer") : (three ? "numbers" : "number");
    std::string s;
    const bool loInf = std::isinf(lo), hiInf = std::isinf(hi);
    if (loInf && hiInf) s = "finite " + noun;
    else if (hiInf && lo == 0 && loOpen) s = "positive " + noun;
    else if (hiInf && lo == 1 && integral) s = "positive " + noun;
    else if (hiInf) s = noun + (loOpen ? " > " : " >= ") + formatted("%g", lo);
    else if (lo == 0 && loOpen) s = "positive " + noun + " up to " + formatted("%g", hi);
    else if (loOpen || hiOpen) s = noun + " between " + formatted("%g", lo) + " and " + formatted("%g", hi);
    else if (integral && lo == 1 && hi >= 2147483647.0) s = "positive " + noun;
    else s = noun + " from " + formatted("%g", lo) + " to " + formatted("%g", hi);
    if (three) s = "three " + s;
    else s = (s[0] == 'i' ? "an " : "a ") + s;
    // "a positive number of world units", but "an integer from 1 to 16384 pixels"
    if (!unit.empty()) s += (std::isdigit(static_cast<unsigned char>(s.back())) ? " " : " of ") + unit;
    if (!loInf && !hiInf && (loOpen || hiOpen) && !(lo == 0 && loOpen && !hiOpen)) s += " (exclusive)";
    return s;
}

std::string Param::defaultText() const {
    if (!defaultNote.empty()) return defaultNote;
    const std::optional<std::vector<std::string>> d = get(Settings{});
    if (!d || d->empty()) return "";
    std::string s;
    for (const std::string& v : *d) s += (s.empty() ? "" : " ") + v;
    return s;
}

std::string Param::helpText() const {
    std::string s = help;
    if (type == ParamType::Flag) return s;
    const std::string d = defaultText();
    if (!d.empty()) s += " (default: " + d + ")";
    return s;
}

ParamBuilder::ParamBuilder(std::string name, unsigned commands, ParamGroup group) {
    p_.name = std::move(name);
    p_.commands = commands;
    p_.group = group;
    p_.lo = -kInf;
    p_.hi = kInf;
    if (group != ParamGroup::Frame) p_.viewerSettable = false;
}

ParamBuilder& ParamBuilder::range(double lo, double hi, bool loOpen, bool hiOpen) {
    p_.lo = lo, p_.hi = hi, p_.loOpen = loOpen, p_.hiOpen = hiOpen;
    return *this;
}

ParamBuilder& ParamBuilder::number(double& (*ref)(Settings&)) {
    p_.type = ParamType::Number;
    storeNums_ = [ref](Settings& s, const Nums& x) { ref(s) = x[0]; };
    // The accessors hand out references for writing; reading through them changes nothing.
    loadNums_ = [ref](const Settings& s) { return std::optional<Nums>(Nums{ref(const_cast<Settings&>(s))}); };
    return *this;
}

ParamBuilder& ParamBuilder::integer(int& (*ref)(Settings&)) {
    p_.type = ParamType::Int;
    integral_ = true;
    storeNums_ = [ref](Settings& s, const Nums& x) { ref(s) = int(x[0]); };
    loadNums_ = [ref](const Settings& s) { return std::optional<Nums>(Nums{double(ref(const_cast<Settings&>(s)))}); };
    return range(-2147483648.0, 2147483647.0);
}

ParamBuilder& ParamBuilder::vec3(Vec3d& (*ref)(Settings&)) {
    p_.type = ParamType::Vec3;
    storeNums_ = [ref](Settings& s, const Nums& x) { ref(s) = {x[0], x[1], x[2]}; };
    loadNums_ = [ref](const Settings& s) {
        const Vec3d& v = ref(const_cast<Settings&>(s));
        return std::optional<Nums>(Nums{v[0], v[1], v[2]});
    };
    return *this;
}

ParamBuilder& ParamBuilder::optionalVec3(std::optional<Vec3d>& (*ref)(Settings&)) {
    p_.type = ParamType::Vec3;
    storeNums_ = [ref](Settings& s, const Nums& x) { ref(s) = Vec3d{x[0], x[1], x[2]}; };
    loadNums_ = [ref](const Settings& s) -> std::optional<Nums> {
        const std::optional<Vec3d>& v = ref(const_cast<Settings&>(s));
        if (!v) return std::nullopt;
        return Nums{(*v)[0], (*v)[1], (*v)[2]};
    };
    return *this;
}

ParamBuilder& ParamBuilder::dims(Dims& (*ref)(Settings&)) {
    p_.type = ParamType::Dims3;
    integral_ = true;
    storeNums_ = [ref](Settings& s, const Nums& x) { ref(s) = {int(x[0]), int(x[1]), int(x[2])}; };
    loadNums_ = [ref](const Settings& s) -> std::optional<Nums> {
        const Dims& d = ref(const_cast<Settings&>(s));
        if (d[0] <= 0) return std::nullopt;  // 0 0 0: the data set's own resolution
        return Nums{double(d[0]), double(d[1]), double(d[2])};
    };
    return range(1, 2147483647.0);
}

ParamBuilder& ParamBuilder::optionalPair(std::optional<std::array<double, 2>>& (*ref)(Settings&)) {
    p_.type = ParamType::Pair;
    storeNums_ = [ref](Settings& s, const Nums& x) { ref(s) = std::array<double, 2>{x[0], x[1]}; };
    loadNums_ = [ref](const Settings& s) -> std::optional<Nums> {
        const auto& v = ref(const_cast<Settings&>(s));
        if (!v) return std::nullopt;
        return Nums{(*v)[0], (*v)[1]};
    };
    return *this;
}

ParamBuilder& ParamBuilder::choiceIndex(int& (*ref)(Settings&), std::vector<std::string> names) {
    p_.type = ParamType::Choice;
    p_.choices = std::move(names);
    storeIndex_ = [ref](Settings& s, std::size_t i) { ref(s) = int(i); };
    loadIndex_ = [ref](const Settings& s) { return std::size_t(ref(const_cast<Settings&>(s))); };
    return *this;
}

ParamBuilder& ParamBuilder::choiceBool(bool& (*ref)(Settings&), std::vector<std::string> names) {
    p_.type = ParamType::Choice;
    p_.choices = std::move(names);
    storeIndex_ = [ref](Settings& s, std::size_t i) { ref(s) = i == 1; };
    loadIndex_ = [ref](const Settings& s) { return std::size_t(ref(const_cast<Settings&>(s)) ? 1 : 0); };
    return *this;
}

ParamBuilder& ParamBuilder::choiceText(std::string& (*ref)(Settings&), std::vector<std::string> names) {
    p_.type = ParamType::Choice;
    p_.choices = std::move(names);
    storeIndex_ = [ref, names = p_.choices](Settings& s, std::size_t i) { ref(s) = names[i]; };
    loadIndex_ = [ref, names = p_.choices](const Settings& s) {
        const std::string& v = ref(const_cast<Settings&>(s));
        for (std::size_t i = 0; i < names.size(); ++i)
            if (names[i] == v) return i;
        return std::size_t(0);
    };
    return *this;
}

ParamBuilder& ParamBuilder::text(std::string& (*ref)(Settings&)) {
    p_.type = ParamType::Text;
    p_.set = [ref](Settings& s, const std::vector<std::string>& v) { ref(s) = v[0]; };
    p_.get = [ref](const Settings& s) -> std::optional<std::vector<std::string>> {
        const std::string& v = ref(const_cast<Settings&>(s));
        if (v.empty()) return std::nullopt;
        return std::vector<std::string>{v};
    };
    return *this;
}

ParamBuilder& ParamBuilder::flag(bool& (*ref)(Settings&)) {
    p_.type = ParamType::Flag;
    p_.set = [ref](Settings& s, const std::vector<std::string>&) { ref(s) = true; };
    p_.get = [ref](const Settings& s) -> std::optional<std::vector<std::string>> {
        if (!ref(const_cast<Settings&>(s))) return std::nullopt;
        return std::vector<std::string>{};
    };
    return *this;
}

ParamBuilder& ParamBuilder::custom(ParamType type, std::function<void(Settings&, const std::vector<std::string>&)> set,
                                   std::function<std::optional<std::vector<std::string>>(const Settings&)> get) {
    p_.type = type;
    p_.set = std::move(set);
    p_.get = std::move(get);
    return *this;
}

ParamBuilder::operator Param() const {
    Param p = p_;
    if (storeNums_) {
        // Numbers: every value parsed and checked against the final range, then stored together.
        const Param range = p_;
        const bool integral = integral_;
        p.set = [range, integral, store = storeNums_](Settings& s, const std::vector<std::string>& values) {
            Nums x;
            for (const std::string& t : values) {
                double v = 0;
                try {
                    v = integral ? double(parseIntegerText(t)) : parseNumberText(t);
                } catch (const ParamError&) {  // said in the parameter's own terms: "must be three positive integers"
                    throw ParamError("must be " + range.rangeText() + ", got " + quoted(t));
                }
                const bool below = range.loOpen ? !(v > range.lo) : !(v >= range.lo);
                const bool above = range.hiOpen ? !(v < range.hi) : !(v <= range.hi);
                if (below || above || !std::isfinite(v))
                    throw ParamError("must be " + range.rangeText() + ", got " + quoted(t).substr(1, quoted(t).size() - 2));
                x.push_back(v);
            }
            if (range.type == ParamType::Pair && !(x[1] > x[0]))
                throw ParamError("must be " + range.rangeText() + ", got " + values[0] + " " + values[1]);
            store(s, x);
        };
        p.get = [integral, load = loadNums_](const Settings& s) -> std::optional<std::vector<std::string>> {
            const std::optional<Nums> x = load(s);
            if (!x) return std::nullopt;
            std::vector<std::string> words;
            for (double v : *x) words.push_back(integral ? std::to_string(static_cast<long long>(v)) : numberText(v));
            return words;
        };
    } else if (storeIndex_) {
        const std::vector<std::string> names = p_.choices;
        const std::string expected = p_.rangeText();
        p.set = [names, expected, store = storeIndex_](Settings& s, const std::vector<std::string>& values) {
            for (std::size_t i = 0; i < names.size(); ++i)
                if (values[0] == names[i]) return store(s, i);
            throw ParamError("must be " + expected + ", got " + quoted(values[0]));
        };
        p.get = [names, load = loadIndex_](const Settings& s) -> std::optional<std::vector<std::string>> {
            const std::size_t i = load(s);
            return std::vector<std::string>{i < names.size() ? names[i] : "unknown"};
        };
    }
    return p;
}

}  // namespace pv
