// Command-line pieces every benchmark executable shares: the option walk and comma-separated lists.
#pragma once
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace pvbench {

// Runs `option(name, value)` for each option of argv in order; value() consumes the argument after it, or throws
// "NAME needs a value". Rejecting unknown names is the callback's job, so each benchmark keeps its own usage line.
inline void forEachOption(int argc, char** argv,
                          const std::function<void(const std::string&, const std::function<std::string()>&)>& option) {
    for (int i = 1; i < argc; ++i) {
        const std::string name = argv[i];
        option(name, [&]() -> std::string {
            if (i + 1 >= argc) throw std::runtime_error(name + " needs a value");
            return argv[++i];
        });
    }
}

inline std::vector<std::string> splitList(const std::string& s) {
    std::vector<std::string> r;
    for (std::size_t p = 0; p <= s.size();) {
        std::size_t q = s.find(',', p);
        if (q == std::string::npos) q = s.size();
        if (q > p) r.push_back(s.substr(p, q - p));
        p = q + 1;
    }
    return r;
}
inline std::vector<int> splitInts(const std::string& s) {
    std::vector<int> r;
    for (const auto& x : splitList(s)) r.push_back(std::stoi(x));
    return r;
}
inline std::vector<double> splitDoubles(const std::string& s) {
    std::vector<double> r;
    for (const auto& x : splitList(s)) r.push_back(std::stod(x));
    return r;
}

}  // namespace pvbench
