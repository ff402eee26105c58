// What settings turn into for the render library: the frame (with a camera file read) and the renderer's options.
#include "input/settings.h"

#include "core/generators.h"
#include "render/camera_file.h"

namespace pv {

RenderOptions frameOptions(const Settings& s) {
    RenderOptions o = s.render;
    if (!s.cameraFile.empty()) o.camera = readPvcc(s.cameraFile);
    checkTimeAllowed(s.in);
    if (findGenerator(s.in.input)) o.time.reset();  // the tornado's time made its field; there is no axis to pick on
    return o;
}

RendererOptions rendererOptions(const Settings& s) {
    RendererOptions o;
    o.backend = s.backend;
    o.device = s.device;
    o.vramBudgetMiB = s.vramBudgetMiB;
    o.hostCacheMiB = s.hostCacheMiB;
    o.progress = s.progress;
    return o;
}

}  // namespace pv
