// Opens the window, the presenting Vulkan device, ImGui and the renderer, runs the frame loop, and tallies validation.
#include "viewer/viewer.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>

#include <cstdio>
#include <memory>

#include "core/error.h"
#include "render/vk_context.h"
#include "viewer/presenter.h"
#include "viewer/view_loop.h"

namespace pv {

namespace {

const char* const kBatch = "; `pvcast render` renders images without a display";

std::string& glfwMessage() {
    static std::string m;
    return m;
}

void onGlfwError(int, const char* description) { glfwMessage() = description ? description : "unknown GLFW error"; }

// GLFW is initialised once per process and terminated on every way out.
struct GlfwSession {
    GlfwSession() {
        glfwSetErrorCallback(onGlfwError);
        if (!glfwInit()) throw Error("cannot open a window: no display (" + glfwMessage() + ")" + kBatch);
        if (!glfwVulkanSupported()) {
            glfwTerminate();
            throw Error("cannot open a window: no Vulkan loader or driver here can present to a window" + std::string(kBatch));
        }
    }
    ~GlfwSession() { glfwTerminate(); }
};

struct ImGuiSession {
    ImGuiSession(GLFWwindow* w) {
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;  // never write imgui.ini into the user's folder
        ImGui::StyleColorsDark();
        ImGui_ImplGlfw_InitForVulkan(w, true);
    }
    ~ImGuiSession() {
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
};

// The presenting device is a context of its own, not the renderer's: the frame API hands every front end a host
// image (the bytes `pvcast render` writes), so sharing a VkDevice would save no copy, and keeping them apart lets
// frames come from the CPU backend or another Vulkan device than the one driving the display.
std::unique_ptr<VulkanContext> presentingContext(GLFWwindow* window, const ViewerOptions& o) {
    VulkanContext::Options co;
    co.validation = o.validation;
    if (o.verbose && !o.quiet) co.log = [](const std::string& line) { std::fprintf(stderr, "present: %s\n", line.c_str()); };
    std::uint32_t n = 0;
    const char** exts = glfwGetRequiredInstanceExtensions(&n);
    if (!exts) throw Error("cannot open a window: GLFW knows no Vulkan surface extension here" + std::string(kBatch));
    for (std::uint32_t i = 0; i < n; ++i) co.instanceExtensions.push_back(exts[i]);
    co.surface = [window](VkInstance instance) {
        VkSurfaceKHR s = VK_NULL_HANDLE;
        const VkResult r = glfwCreateWindowSurface(instance, window, nullptr, &s);
        if (r != VK_SUCCESS) throw Error("cannot make a Vulkan surface for the window (" + glfwMessage() + ")" + kBatch);
        return s;
    };
    try {
        return std::make_unique<VulkanContext>(co);
    } catch (const Error& e) {
        const std::string what = e.what();
        throw Error(what.find("pvcast render") == std::string::npos ? what + kBatch : what);
    }
}

}  // namespace

int runViewer(const ViewerOptions& o) {
    if (!o.renderCommand || !o.applyFlags || !o.reopen) throw Error("internal: the viewer needs the command line's spelling of render flags");
    ViewerOptions opts = o;
    opts.roles.input("the script", o.script);
    opts.roles.output("--frame-log", o.frameLog);
    opts.roles.output("--screenshot", o.screenshot);
    std::vector<ScriptStep> script = o.script.empty() ? std::vector<ScriptStep>{} : readScript(o.script);  // typos first
    // and every file the script writes, against the inputs and the standing outputs, before the window opens.
    for (const ScriptStep& s : script)
        if (s.writes()) try {
                opts.roles.checkWrite("`" + s.word + "`", s.args[0]);
            } catch (const Error& e) {
                throw Error(o.script + ":" + std::to_string(s.line) + ": " + e.what());
            }
    GlfwSession glfw;
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    const std::string title = "pvcast view";
    std::unique_ptr<GLFWwindow, void (*)(GLFWwindow*)> window(
        glfwCreateWindow(o.frame.width, o.frame.height, title.c_str(), nullptr, nullptr), glfwDestroyWindow);
    if (!window) throw Error("cannot open a window (" + glfwMessage() + ")" + kBatch);
    std::unique_ptr<VulkanContext> ctx = presentingContext(window.get(), o);
    auto renderer = std::make_unique<FrameRenderer>(o.scene, o.renderer);
    if (o.verbose && !o.quiet)
        std::fprintf(stderr, "view: presenting on %s, frames from %s (%s)\n", ctx->info().describe().c_str(),
                     renderer->deviceName().c_str(), renderer->backend().c_str());
    std::vector<std::string> messages;
    {
        Presenter presenter(window.get(), *ctx);
        ImGuiSession imgui(window.get());
        presenter.initImGui();
        try {
            ViewLoop loop(opts, std::move(script), window.get(), presenter, renderer);
            loop.run();
            for (const std::string& m : loop.replacedMessages()) messages.push_back("renderer: " + m);
        } catch (...) {
            presenter.shutdownImGui();
            throw;
        }
        presenter.shutdownImGui();
    }
    for (const std::string& m : ctx->messages()) messages.push_back("presenting device: " + m);
    for (const std::string& m : renderer->validationMessages()) messages.push_back("renderer: " + m);
    if (!o.validation) return 0;
    for (const std::string& m : messages) std::fprintf(stderr, "pvcast: validation: %s\n", m.c_str());
    if (!messages.empty()) throw Error(std::to_string(messages.size()) + " Vulkan validation messages (listed above)");
    if (!o.quiet) std::printf("validation layers on: no messages from the presenting device or the renderer\n");
    return 0;
}

}  // namespace pv
