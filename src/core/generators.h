// Analytic flow fields generated in code: the data sets with known PV lines that tests and benchmarks use.
#pragma once
#include <string>
#include <vector>

#include "core/grid.h"

namespace pv {

struct GeneratorInfo {
    std::string name;
    std::string description;
    Dims defaultDims;
    Vec3d lo, hi;  // the domain; nodes span it exactly
};

const std::vector<GeneratorInfo>& generators();
const GeneratorInfo* findGenerator(const std::string& name);

// The lattice a data set is sampled on: `dims` nodes spanning its domain exactly ({0,0,0} picks the default).
// The dense generator and the streaming converter both use it, so their samples agree bit for bit.
Lattice generatorLattice(const std::string& name, Dims dims = {0, 0, 0});

// Samples the named field on `dims` nodes spanning its domain (dims {0,0,0} picks the default).
// `time` is the tornado's time parameter; the other fields ignore it.
Grid generate(const std::string& name, Dims dims = {0, 0, 0}, double time = 0.0);

// The analytic velocity at one point, for tests that compare against the closed form.
Vec3d evaluate(const std::string& name, const Vec3d& x, double time = 0.0);

}  // namespace pv
