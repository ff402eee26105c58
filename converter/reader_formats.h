// Internal to the converter's readers: the per-format openers behind openVolume and the checks they share.
#pragma once
#include <memory>
#include <string>

#include "converter/volume_reader.h"

namespace pv {

// A Volume needs at least 2 nodes per axis; a Frame (one time step of a 2D series) needs NX NY 1, and
// its default array may have 2 or 3 components.
enum class Shape { Volume, Frame };

std::unique_ptr<VolumeReader> openRawVolume(const std::string& path, const ReaderOptions& opts, Shape shape);
std::unique_ptr<VolumeReader> openNrrdVolume(const std::string& path, Shape shape);
std::unique_ptr<VolumeReader> openVtkLegacyVolume(const std::string& path, const ReaderOptions& opts, Shape shape);
std::unique_ptr<VolumeReader> openVtiVolume(const std::string& path, const ReaderOptions& opts, Shape shape);
std::unique_ptr<VolumeReader> openVdbVolume(const std::string& path, const ReaderOptions& opts, Shape shape);
std::unique_ptr<VolumeReader> openGerrisVolume(const std::string& path, const ReaderOptions& opts, Shape shape);

// openVolume with the shape made explicit (openVolume itself asks for a Volume).
std::unique_ptr<VolumeReader> openAnyVolume(const std::string& path, const ReaderOptions& opts, Shape shape);

// The largest float32 payload a header may claim (1 PiB): beyond it no file on any disk could hold the data.
constexpr std::size_t kMaxLatticeBytes = std::size_t(1) << 50;

// Throws pv::Error("'<path>': ...") unless the dims fit the shape and kMaxLatticeBytes,
// the spacing is positive and finite, the origin finite and 1 <= components <= 1024.
void checkLattice(const std::string& path, const Lattice& l, int components, Shape shape);

// Whether a stored array of this many components can be the default choice for the shape.
inline bool defaultComponents(int comps, Shape shape) { return comps == 3 || (shape == Shape::Frame && comps == 2); }

}  // namespace pv
