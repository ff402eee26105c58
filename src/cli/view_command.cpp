// `pvcast view`: opens the input as `render` would and hands it to the viewer library, when pvcast has one.
#include <cstdio>

#include "cli/command_line.h"
#include "cli/file_roles.h"
#include "core/error.h"
#include "input/scene.h"

#ifdef PV_HAVE_VIEWER
#include "viewer/viewer.h"
#endif

namespace pv {

int runView(const Command& c) {
#ifdef PV_HAVE_VIEWER
    if (c.listDevices) {
        for (const std::string& d : listVulkanDevices()) std::printf("%s\n", d.c_str());
        return 0;
    }
    ViewerOptions o;
    o.frame = frameOptions(c);
    o.renderer = terminalRendererOptions(c);
    o.renderer.progress = false;  // the window shows progress; a terminal bar would only interleave with it
    o.renderer.vulkan.validation = c.validation;
    o.scene = openScene(c.in, c.timeSeries, false);
    o.script = c.script;
    o.screenshot = c.screenshot;
    o.frameLog = c.frameLog;
    o.roles = fileRoles(c);
    o.validation = c.validation;
    o.coarseStride = c.coarseStride;
    o.verbose = c.verbose;
    o.quiet = c.quiet;
    o.input = c.in;
    o.inputFixed = convertedInput(c.in);
    o.renderCommand = [c](const ViewState& st, const std::string& output) {
        return renderCommandLine(c, st.frame, output, &st.input);
    };
    o.applyFlags = [c](const ViewState& st, const std::vector<std::string>& flags) {
        ViewState next = st;
        next.frame = applyRenderFlags(c, st.frame, flags, &next.input);
        return next;
    };
    o.reopen = [c](const InputOptions& in) { return reopenScene(c.in, in, c.timeSeries); };
    return runViewer(o);
#else
    (void)c;
    throw Error("this pvcast was built without the viewer (it needs libglfw3-dev and libimgui-dev at build time); "
                "`pvcast render` writes images without it");
#endif
}

}  // namespace pv
