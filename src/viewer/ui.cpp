// The ImGui windows. Every widget edits a RenderOptions field that `pvcast render` has a flag for.
#include "viewer/ui.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cstdio>
#include <cmath>

#include "core/extract.h"
#include "input/params.h"

namespace pv {

namespace {

const char* const kSkips[] = {"none", "mask", "hdda"};
const char* const kTubes[] = {"cylinder", "sphere"};
const char* const kColorBy[] = {"class", "swirl"};

// A combo over the colormaps; `withRamp` offers the context volume's blue-to-red ramp too.
bool colormapCombo(const char* label, int& id, bool withRamp) {
    bool changed = false;
    if (ImGui::BeginCombo(label, colormapName(id))) {
        for (int i = withRamp ? 0 : 1; i < pvk::PV_CMAP_COUNT; ++i)
            if (ImGui::Selectable(colormapName(i), i == id)) id = i, changed = true;
        ImGui::EndCombo();
    }
    return changed;
}

void tubeWidgets(RenderOptions& f, const RadiusLimits& lim) {
    float swirl = float(f.minSwirl);
    if (ImGui::DragFloat("min swirl", &swirl, 0.005f, 0.0f, FLT_MAX, "%.4f")) f.minSwirl = std::max(0.0f, swirl);
    float r = float(f.radius > 0 ? f.radius : lim.defaultRadius);
    if (lim.capped) {
        if (ImGui::SliderFloat("tube radius", &r, float(lim.maxRadius * 0.05), float(lim.maxRadius), "%.4g")) f.radius = r;
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("capped at %.4g, the radius the container's mask was dilated by:\nwider tubes would be cut "
                              "where the mask ends (pvcast convert --radius makes a wider one)", lim.maxRadius);
    } else {
        if (ImGui::DragFloat("tube radius", &r, float(lim.defaultRadius * 0.01), float(lim.defaultRadius * 0.01), FLT_MAX, "%.4g"))
            f.radius = std::max(r, float(lim.defaultRadius * 0.01));
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("dense input: a wider radius recomputes the mask");
    }
    ImGui::SliderInt("Newton steps", &f.iterations, 1, 100);
    float step = float(f.stepVoxels);
    if (ImGui::SliderFloat("step (voxels)", &step, 0.05f, 8.0f, "%.3f", ImGuiSliderFlags_Logarithmic)) f.stepVoxels = step;
    ImGui::Combo("skip", &f.skip, kSkips, 3);
    int tubes = f.spheres ? 1 : 0;
    if (ImGui::Combo("tubes", &tubes, kTubes, 2)) f.spheres = tubes == 1;
    int cubic = f.cubic ? 1 : 0;
    if (ImGui::Combo("reconstruction", &cubic, kReconstructions, 2)) f.cubic = cubic == 1;
    ImGui::Checkbox("corelines", &f.showCores);
    ImGui::SameLine();
    ImGui::Checkbox("bifurcations", &f.showBifurcations);
}

void colourWidgets(RenderOptions& f) {
    ImGui::Combo("colour by", &f.colorBy, kColorBy, 2);
    if (f.colorBy == pvk::PV_COLOR_SWIRL) {
        colormapCombo("colormap", f.colormap, false);
        bool custom = bool(f.colorRange);
        if (ImGui::Checkbox("own range", &custom)) {
            if (custom) f.colorRange = std::array<double, 2>{0.0, 1.0};
            else f.colorRange.reset();
        }
        if (f.colorRange) {
            float lo = float((*f.colorRange)[0]), hi = float((*f.colorRange)[1]);
            if (ImGui::DragFloatRange2("swirl range", &lo, &hi, 0.01f, -FLT_MAX, FLT_MAX, "%.3f", "%.3f") && hi > lo)
                f.colorRange = std::array<double, 2>{lo, hi};
        } else {
            ImGui::TextDisabled("range: 0 to half the peak vorticity");
        }
    }
    ImGui::Checkbox("context volume (DVR)", &f.dvr);
    if (f.dvr) {
        // 0 is the data's own opacity (render_options.h contextOpacity), which the box below stands for.
        bool own = f.dvrOpacity > 0;
        if (ImGui::Checkbox("own opacity", &own)) f.dvrOpacity = own ? kFallbackOpacity : 0.0;
        if (own) {
            float op = float(f.dvrOpacity);
            if (ImGui::SliderFloat("opacity", &op, 0.001f, 10.0f, "%.4f", ImGuiSliderFlags_Logarithmic)) f.dvrOpacity = op;
        } else {
            ImGui::TextDisabled("opacity: from the data");
        }
        colormapCombo("DVR colormap", f.dvrColormap, true);
    }
    float bg[3] = {float(f.background[0]), float(f.background[1]), float(f.background[2])};
    if (ImGui::ColorEdit3("background", bg)) f.background = {bg[0], bg[1], bg[2]};
    // Drawn over the frame by the render library (render/annotate.h), as `render --outline --legend --axes` does.
    ImGui::Checkbox("outline", &f.outline);
    ImGui::SameLine();
    ImGui::Checkbox("legend", &f.legend);
    ImGui::SameLine();
    ImGui::Checkbox("axes", &f.axes);
}

// The objective observer (--observer, --observer-radius): a radius is applied when the slider is let go, so a drag
// starts one recompute, not one per value passed.
void observerWidgets(const LiveControls& live, UiActions& a) {
    if (!live.available) {
        ImGui::TextDisabled("fixed when the container was converted");
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("pvcast convert --observer-radius R makes another; or view the snapshots (--series)");
        return;
    }
    int optimal = live.observer == "optimal" ? 1 : 0;
    const char* const choices[] = {"none", "optimal"};
    if (ImGui::Combo("observer", &optimal, choices, 2)) a.observer = choices[optimal];
    static int radius = 0;  // the slider's value while it is dragged
    if (!ImGui::IsAnyItemActive()) radius = live.radius;
    const Param* p = findParam("observer-radius");
    ImGui::SliderInt("observer radius", &radius, int(p->lo), std::min(int(p->hi), 16), "%d voxels");
    if (ImGui::IsItemDeactivatedAfterEdit() && radius != live.radius) a.observerRadius = radius;
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("the neighbourhood the optimal observer makes steady: a cube of 2R + 1 nodes a side;\n"
                          "the observed fields are recomputed in the background (the step shown first)");
    if (live.recomputing) ImGui::TextDisabled("recomputing the fields ...");
}

void overlay(const ViewStatus& s) {
    ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_Always);
    ImGui::SetNextWindowBgAlpha(0.55f);
    const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav;
    ImGui::Begin("overlay", nullptr, flags);
    // The time of a frame that rendered, not ImGui's frame rate: an idle viewer waits for events and draws seldom.
    ImGui::Text("%.0f ms per frame (%.1f fps)   %s on %s", s.frameMs, s.frameMs > 0 ? 1e3 / s.frameMs : 0.0, s.backend.c_str(),
                s.device.c_str());
    if (s.converged) ImGui::Text("converged (%d passes)", s.passes);
    else ImGui::Text("refining: pass %d of %d (every %d. pixel)", s.pass, s.passes, s.stride);
    // Always the same lines, so the auto-sized window does not change size (and clip a frame) when a frame converges.
    if (s.haveConverged) {
        ImGui::Text("last frame: %.3f s (ray casting %.3f s)", s.convergedSeconds, s.work.seconds);
        ImGui::Text("%llu samples, %llu seeds, %llu hits", static_cast<unsigned long long>(s.work.samples),
                    static_cast<unsigned long long>(s.work.seeds), static_cast<unsigned long long>(s.work.hits));
    } else {
        ImGui::TextUnformatted("last frame: -");
        ImGui::TextUnformatted("samples, seeds, hits: -");
    }
    if (s.paging.paged)
        ImGui::Text("paging: %d passes, %llu bricks loaded (%llu distinct, reload %.2f), %llu from the host cache",
                    s.paging.passes, static_cast<unsigned long long>(s.paging.loaded),
                    static_cast<unsigned long long>(s.paging.distinct), s.paging.reloadFactor(),
                    static_cast<unsigned long long>(s.paging.cacheHits));
    if (s.times)
        ImGui::Text("t = %g (step %zu of %zu)%s", s.times->times()[s.step], s.step + 1, s.times->size(),
                    s.playing ? ", playing" : "");
    if (!s.message.empty()) ImGui::TextUnformatted(s.message.c_str());
    ImGui::End();
}

// The time slider and play button of a series, along the window's bottom edge.
void timeBar(const ViewStatus& s, UiActions& a) {
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(8, io.DisplaySize.y - 8), ImGuiCond_Always, ImVec2(0, 1));
    ImGui::SetNextWindowSize(ImVec2(std::max(200.0f, io.DisplaySize.x - 16), 0), ImGuiCond_Always);
    ImGui::SetNextWindowBgAlpha(0.6f);
    const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoNav;
    ImGui::Begin("time", nullptr, flags);
    if (ImGui::Button(s.playing ? "pause" : "play")) a.togglePlay = true;
    ImGui::SameLine();
    if (ImGui::ArrowButton("back", ImGuiDir_Left)) a.stepBy = -1;
    ImGui::SameLine();
    if (ImGui::ArrowButton("on", ImGuiDir_Right)) a.stepBy = 1;
    ImGui::SameLine();
    int k = int(s.step);
    char label[64];
    std::snprintf(label, sizeof label, "t = %g", s.times->times()[s.step]);
    ImGui::PushItemWidth(-1);
    if (ImGui::SliderInt("##step", &k, 0, int(s.times->size()) - 1, label)) a.toStep = k;
    ImGui::PopItemWidth();
    ImGui::End();
}

const char* const kHelp[][2] = {
    {"left drag", "orbit about the focal point"}, {"right or shift + left drag", "pan"},
    {"wheel, + / -", "zoom"},                    {"arrow keys", "orbit by 5 degrees"},
    {"R", "reset to the first view"},             {"F / C", "the far view / the close-up"},
    {"S", "screenshot of the converged frame"},   {"K", "save the camera (.pvcc)"},
    {"P", "print the pvcast render command"},     {"Tab", "parameter panel"},
    {"H, F1", "this help"},                       {"[ / ]", "a time series: step back / on"},
    {"space", "play / pause the series"},         {"Q, Esc", "quit"}};

void help(UiPanels& panels) {
    ImGui::SetNextWindowPos(ImVec2(8, 160), ImGuiCond_FirstUseEver);
    if (ImGui::Begin("help", &panels.help, ImGuiWindowFlags_AlwaysAutoResize)) {
        for (const auto& row : kHelp) {
            ImGui::TextUnformatted(row[0]);
            ImGui::SameLine(220);
            ImGui::TextUnformatted(row[1]);
        }
    }
    ImGui::End();
}

}  // namespace

UiActions drawUi(RenderOptions& f, const ViewStatus& s, const RadiusLimits& lim, UiPanels& panels, const LiveControls& live) {
    UiActions a;
    overlay(s);
    if (s.times) timeBar(s, a);
    if (panels.help) help(panels);
    if (!panels.parameters) return a;
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 8, 8), ImGuiCond_FirstUseEver, ImVec2(1, 0));
    ImGui::SetNextWindowSize(ImVec2(280, 0), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowBgAlpha(0.75f);
    if (ImGui::Begin("parameters", &panels.parameters, ImGuiWindowFlags_AlwaysAutoResize)) {
        ImGui::PushItemWidth(110);
        if (ImGui::CollapsingHeader("tubes", ImGuiTreeNodeFlags_DefaultOpen)) tubeWidgets(f, lim);
        if (ImGui::CollapsingHeader("colour")) colourWidgets(f);
        if (ImGui::CollapsingHeader("observer", live.observer == "optimal" ? ImGuiTreeNodeFlags_DefaultOpen : 0))
            observerWidgets(live, a);
        ImGui::PopItemWidth();
        if (ImGui::CollapsingHeader("view")) {
            a.reset = ImGui::Button("reset (R)");
            ImGui::SameLine();
            a.far = ImGui::Button("far (F)");
            ImGui::SameLine();
            a.closeUp = ImGui::Button("close-up (C)");
            a.screenshot = ImGui::Button("screenshot (S)");
            ImGui::SameLine();
            a.saveCamera = ImGui::Button("save camera (K)");
            a.printCommand = ImGui::Button("pvcast render command (P)");
            ImGui::SameLine();
            if (ImGui::Button("help (H)")) panels.help = !panels.help;
            if (!s.command.empty()) ImGui::TextWrapped("%s", s.command.c_str());
        }
    }
    ImGui::End();
    return a;
}

UiActions shortcuts(UiPanels& panels) {
    UiActions a;
    if (ImGui::GetIO().WantCaptureKeyboard) return a;
    a.reset = ImGui::IsKeyPressed(GLFW_KEY_R, false);
    a.far = ImGui::IsKeyPressed(GLFW_KEY_F, false);
    a.closeUp = ImGui::IsKeyPressed(GLFW_KEY_C, false);
    a.screenshot = ImGui::IsKeyPressed(GLFW_KEY_S, false);
    a.saveCamera = ImGui::IsKeyPressed(GLFW_KEY_K, false);
    a.printCommand = ImGui::IsKeyPressed(GLFW_KEY_P, false);
    a.quit = ImGui::IsKeyPressed(GLFW_KEY_Q, false) || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE, false);
    if (ImGui::IsKeyPressed(GLFW_KEY_LEFT_BRACKET, false)) a.stepBy = -1;
    if (ImGui::IsKeyPressed(GLFW_KEY_RIGHT_BRACKET, false)) a.stepBy = 1;
    a.togglePlay = ImGui::IsKeyPressed(GLFW_KEY_SPACE, false);
    if (ImGui::IsKeyPressed(GLFW_KEY_TAB, false)) panels.parameters = !panels.parameters;
    if (ImGui::IsKeyPressed(GLFW_KEY_H, false) || ImGui::IsKeyPressed(GLFW_KEY_F1, false)) panels.help = !panels.help;
    return a;
}

}  // namespace pv
