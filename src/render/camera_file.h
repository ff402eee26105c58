// ParaView camera files (.pvcc): what `render --camera`, `view --camera` and the viewer's "save camera" read and write.
#pragma once
#include <string>

#include "render/camera.h"

namespace pv {

// Reads CameraPosition, CameraFocalPoint, CameraViewUp and CameraViewAngle (default 30) of a ParaView camera
// configuration. Throws pv::Error naming the file and what is wrong (not XML, another root element, a missing or
// short property, a value that is not a finite number, a parallel projection, which pvcast does not render).
// The file is read under the input policy (core/files.h readInputFile): a regular file of at most 1 MiB.
CameraSpec readPvcc(const std::string& path);
// The same from the file's text, `path` naming it in messages (the fuzzer's entry).
CameraSpec parsePvcc(const std::string& xml, const std::string& path);

// Writes the camera as ParaView's vtkSMCameraConfigurationWriter does (the centre of rotation at the focal point,
// perspective projection), with round-trip precision, atomically. Needs an explicit position and target.
void writePvcc(const std::string& path, const CameraSpec& camera);

// The file's text, for writePvcc and tests.
std::string pvccText(const CameraSpec& camera);

}  // namespace pv
