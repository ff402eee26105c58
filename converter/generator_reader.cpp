// A VolumeReader over pv::evaluate: each requested z-slice is sampled from the closed form.
#include "converter/generator_reader.h"

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include "core/error.h"
#include "core/generators.h"

namespace pv {

namespace {

class GeneratorReader final : public VolumeReader {
public:
    GeneratorReader(const std::string& name, const Lattice& L, double time) : name_(name), time_(time) {
        lattice_ = L;
        components_ = 3;
        description_ = "data set " + name;
        path_ = name;
    }
    void readSlices(int k0, int k1, float* out) override {
        checkSliceRange(k0, k1);
        const Dims& n = lattice_.dims;
        tbb::parallel_for(tbb::blocked_range2d<int>(k0, k1, 0, n[1]), [&](const tbb::blocked_range2d<int>& r) {
            for (int k = r.rows().begin(); k != r.rows().end(); ++k)
                for (int j = r.cols().begin(); j != r.cols().end(); ++j)
                    for (int i = 0; i < n[0]; ++i) {
                        Vec3d v = evaluate(name_, lattice_.world(i, j, k), time_);
                        float* o = out + ((std::size_t(k - k0) * n[1] + j) * n[0] + i) * 3;
                        for (int a = 0; a < 3; ++a) o[a] = float(v[a]);
                    }
        });
    }

private:
    std::string name_;
    double time_;
};

}  // namespace

std::unique_ptr<VolumeReader> openGenerator(const std::string& name, Dims dims, double time) {
    return std::make_unique<GeneratorReader>(name, generatorLattice(name, dims), time);
}

}  // namespace pv
