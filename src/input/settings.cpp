// What settings turn into for the render library: the frame (with a camera file read) and the renderer's options.
#include "input/settings.h"

#include "render/camera_file.h"

namespace pv {

RenderOptions frameOptions(const Settings& s) {
    RenderOptions o = s.render;
    if (!s.cameraFile.empty()) o.camera = readPvcc(s.cameraFile);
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
