// Serves an analytic data set through the streaming reader interface, computing slices on demand.
#pragma once
#include <memory>
#include <string>

#include "converter/volume_reader.h"

namespace pv {

// Slices are evaluated when read, so converting a 1024^3 generator never holds the whole field.
std::unique_ptr<VolumeReader> openGenerator(const std::string& name, Dims dims, double time);

}  // namespace pv
