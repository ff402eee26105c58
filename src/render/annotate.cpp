// The annotation overlay: anti-aliased lines, text quads from stb_easy_font and colour bars, blended into RGBA8.
#include "render/annotate.h"

#include <stb/stb_easy_font.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

namespace pv {

namespace {

using pvk::vec3;

struct Rgb {
    float r, g, b;
};

Rgb rgb(vec3 c) { return {c.x, c.y, c.z}; }

// Annotations are grey, light on a dark background and dark on a light one.
Rgb ink(vec3 bg) {
    const float lum = 0.2126f * bg.x + 0.7152f * bg.y + 0.0722f * bg.z;
    return lum < 0.5f ? Rgb{0.92f, 0.92f, 0.92f} : Rgb{0.08f, 0.08f, 0.08f};
}

Rgb shadowOf(Rgb c) { return c.r > 0.5f ? Rgb{0.f, 0.f, 0.f} : Rgb{1.f, 1.f, 1.f}; }

class Canvas {
public:
    Canvas(std::vector<std::uint8_t>& rgba, int w, int h) : px_(rgba), w_(w), h_(h) {}
    int width() const { return w_; }
    int height() const { return h_; }

    void blend(int x, int y, Rgb c, float a) {
        if (x < 0 || y < 0 || x >= w_ || y >= h_ || !(a > 0.f)) return;
        a = std::min(a, 1.f);
        std::uint8_t* p = &px_[(std::size_t(y) * w_ + x) * 4];
        const float cc[3] = {c.r, c.g, c.b};
        for (int k = 0; k < 3; ++k) {
            const float v = p[k] / 255.f * (1.f - a) + std::clamp(cc[k], 0.f, 1.f) * a;
            p[k] = std::uint8_t(std::lround(v * 255.f));
        }
    }
    // The pixels [x0, x1) x [y0, y1).
    void rect(float x0, float y0, float x1, float y1, Rgb c, float a = 1.f) {
        for (int y = int(std::floor(y0)); y < int(std::ceil(y1)); ++y)
            for (int x = int(std::floor(x0)); x < int(std::ceil(x1)); ++x) {
                // Coverage of the pixel by the rectangle, so fractional edges blend.
                const float cx = std::min(x1, float(x + 1)) - std::max(x0, float(x));
                const float cy = std::min(y1, float(y + 1)) - std::max(y0, float(y));
                if (cx > 0 && cy > 0) blend(x, y, c, a * cx * cy);
            }
    }
    // An anti-aliased line of width `w` from a to b (pixel coordinates, centres at + 0.5); `visible` decides per
    // pixel by the segment's parameter there (the outline's depth test).
    template <class Visible>
    void line(float ax, float ay, float bx, float by, float w, Rgb c, float a, Visible visible) {
        const float r = 0.5f * w + 1.f;
        const int x0 = std::max(0, int(std::floor(std::min(ax, bx) - r))), x1 = std::min(w_ - 1, int(std::ceil(std::max(ax, bx) + r)));
        const int y0 = std::max(0, int(std::floor(std::min(ay, by) - r))), y1 = std::min(h_ - 1, int(std::ceil(std::max(ay, by) + r)));
        const float dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const float px = x + 0.5f - ax, py = y + 0.5f - ay;
                const float u = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.f, 1.f) : 0.f;
                const float ex = px - u * dx, ey = py - u * dy;
                const float cover = std::clamp(0.5f * w + 0.5f - std::sqrt(ex * ex + ey * ey), 0.f, 1.f);
                if (cover > 0 && visible(x, y, u)) blend(x, y, c, a * cover);
            }
    }
    void line(float ax, float ay, float bx, float by, float w, Rgb c, float a) {
        line(ax, ay, bx, by, w, c, a, [](int, int, float) { return true; });
    }

private:
    std::vector<std::uint8_t>& px_;
    int w_, h_;
};

// stb_easy_font's glyphs are quads on a grid of about 6 x 7 units per character; `scale` pixels per unit.
struct Text {
    float scale;
    float width(const std::string& s) const {
        return scale * float(stb_easy_font_width(const_cast<char*>(s.c_str())));
    }
    float height() const { return scale * 7.f; }
    // Draws s with its top-left at (x, y), over a one-unit shadow that keeps it readable over any image.
    void draw(Canvas& cv, float x, float y, const std::string& s, Rgb c) const {
        static thread_local std::vector<char> buf(1 << 16);
        const int quads = stb_easy_font_print(0, 0, const_cast<char*>(s.c_str()), nullptr, buf.data(), int(buf.size()));
        const Rgb sh = shadowOf(c);
        for (int pass = 0; pass < 2; ++pass)
            for (int q = 0; q < quads; ++q) {
                const float* v0 = reinterpret_cast<const float*>(&buf[std::size_t(q) * 64]);
                const float* v2 = reinterpret_cast<const float*>(&buf[std::size_t(q) * 64 + 32]);
                const float off = pass == 0 ? std::max(1.f, scale * 0.5f) : 0.f;
                cv.rect(x + v0[0] * scale + off, y + v0[1] * scale + off, x + v2[0] * scale + off, y + v2[1] * scale + off,
                        pass == 0 ? sh : c, pass == 0 ? 0.6f : 1.f);
            }
    }
};

std::string number(double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", x);
    return b;
}

// The pixel (x right, y down, centres at + 0.5) that world point q projects to, and its distance along the view
// axis; false behind the eye. The inverse of pv_camera_ray.
bool project(const pvk::pv_render_params& p, vec3 q, float& x, float& y, float& z) {
    const vec3 d = q - p.cam_pos;
    z = pvk::dot(d, p.cam_forward);
    if (!(z > 1e-6f)) return false;
    const float aspect = float(p.width) / float(p.height);
    const float sx = pvk::dot(d, p.cam_right) / (z * p.tan_half_fov * aspect);
    const float sy = pvk::dot(d, p.cam_up) / (z * p.tan_half_fov);
    x = (sx + 1.f) * 0.5f * float(p.width);
    y = (1.f - sy) * 0.5f * float(p.height);
    return true;
}

// The box's 12 edges, each drawn where no tube lies in front of it.
void drawOutline(Canvas& cv, const std::vector<float>& depth, const pvk::pv_render_params& p, float w, Rgb c) {
    const vec3 lo = p.box_lo, hi = p.box_hi;
    auto corner = [&](int n) { return vec3((n & 1) ? hi.x : lo.x, (n & 2) ? hi.y : lo.y, (n & 4) ? hi.z : lo.z); };
    for (int n = 0; n < 8; ++n)
        for (int a = 0; a < 3; ++a) {
            if (n & (1 << a)) continue;
            vec3 A = corner(n), B = corner(n | (1 << a));
            // Clip the edge to the half-space in front of the eye.
            const float za = pvk::dot(A - p.cam_pos, p.cam_forward), zb = pvk::dot(B - p.cam_pos, p.cam_forward);
            const float zmin = 1e-3f * (std::abs(za) + std::abs(zb) + 1e-6f);
            if (za < zmin && zb < zmin) continue;
            if (za < zmin) A = A + (B - A) * ((zmin - za) / (zb - za));
            if (zb < zmin) B = B + (A - B) * ((zmin - zb) / (za - zb));
            float ax, ay, az, bx, by, bz;
            if (!project(p, A, ax, ay, az) || !project(p, B, bx, by, bz)) continue;
            cv.line(ax, ay, bx, by, w, c, 0.8f, [&](int x, int y, float u) {
                const float t = depth[std::size_t(y) * cv.width() + x];
                if (t < 0.f) return true;
                // Screen-space u to the edge's own parameter (1/z is linear on the screen), then its distance.
                const float s = u / bz / ((1.f - u) / az + u / bz);
                return pvk::length(A + (B - A) * s - p.cam_pos) <= t;
            });
        }
}

// A horizontal colour bar with its ends' values below it and its title above, its top-left at (x, y).
template <class Colour>
void drawBar(Canvas& cv, const Text& tx, float x, float y, float w, float h, const std::string& title, double lo,
             double hi, Rgb inkc, Colour colour) {
    tx.draw(cv, x, y, title, inkc);
    const float top = y + tx.height() + tx.scale * 3;
    for (int i = 0; i < int(w); ++i) cv.rect(x + i, top, x + i + 1, top + h, rgb(colour((i + 0.5f) / w)));
    const float lw = std::max(1.f, tx.scale * 0.5f);
    cv.rect(x - lw, top - lw, x + w + lw, top, inkc, 0.8f);
    cv.rect(x - lw, top + h, x + w + lw, top + h + lw, inkc, 0.8f);
    cv.rect(x - lw, top, x, top + h, inkc, 0.8f);
    cv.rect(x + w, top, x + w + lw, top + h, inkc, 0.8f);
    const std::string l = number(lo), r = number(hi);
    tx.draw(cv, x, top + h + tx.scale * 3, l, inkc);
    tx.draw(cv, x + w - tx.width(r), top + h + tx.scale * 3, r, inkc);
}

float barBlock(const Text& tx, float h) { return tx.height() * 2 + tx.scale * 9 + h; }

// The legend in the lower right corner (the viewer's panels hold the upper one): the line classes or the tubes'
// colormap, then the context's bar.
void drawLegend(Canvas& cv, const Text& tx, const pvk::pv_render_params& p, Rgb inkc) {
    const float margin = tx.scale * 8, gap = tx.scale * 4;
    const float barW = std::min(0.3f * float(cv.width()), tx.scale * 110), barH = tx.scale * 6;
    const char* swirlTitle = "swirling strength (1/time)";
    const char* contextTitle = "vorticity magnitude (1/time)";
    const std::pair<int, const char*> classes[] = {{pvk::PV_CLASS_CORE, "vortex coreline"},
                                                   {pvk::PV_CLASS_BIFURCATION, "bifurcation line"}};
    const bool swirl = p.color_by == pvk::PV_COLOR_SWIRL;
    // The block's size first, so that it can sit on the corner.
    const float sw = tx.height();
    float colW = 0, height = 0, classW = 0;
    int shown = 0;
    if (swirl) {
        colW = std::max(barW, tx.width(swirlTitle));
        height += barBlock(tx, barH);
    } else {
        for (const auto& [cls, name] : classes)
            if (pvk::pv_class_shown(p, cls)) {
                classW = std::max(classW, sw + gap + tx.width(name));
                ++shown;
            }
        colW = classW;
        height += float(shown) * (sw + gap) - (shown ? gap : 0.f);
    }
    if (p.dvr != 0) {
        colW = std::max({colW, barW, tx.width(contextTitle)});
        height += (height > 0 ? 2 * gap : 0.f) + barBlock(tx, barH);
    }
    const float x = float(cv.width()) - margin - colW;
    float y = float(cv.height()) - margin - height;
    if (swirl) {
        drawBar(cv, tx, x, y, barW, barH, swirlTitle, p.color_lo, p.color_hi, inkc, [&](float u) {
            return pvk::pv_tube_color(p, pvk::PV_CLASS_CORE, p.color_lo + u * (p.color_hi - p.color_lo));
        });
        y += barBlock(tx, barH) + 2 * gap;
    } else {
        for (const auto& [cls, name] : classes) {
            if (!pvk::pv_class_shown(p, cls)) continue;
            cv.rect(x, y, x + sw, y + sw, rgb(pvk::pv_class_color(cls)));
            tx.draw(cv, x + sw + gap, y, name, inkc);
            y += sw + gap;
        }
        y += gap;
    }
    if (p.dvr != 0)
        drawBar(cv, tx, x, y, barW, barH, contextTitle, 0.0, p.context_max, inkc, [&](float u) {
            return p.dvr_colormap == pvk::PV_CMAP_RAMP ? pvk::pv_ramp(u) : pvk::pv_colormap(p.dvr_colormap, u);
        });
}

// x, y and z as the camera sees their directions, from a point near the lower left corner.
void drawAxes(Canvas& cv, const Text& tx, const pvk::pv_render_params& p, float w) {
    const float len = tx.scale * 22, margin = tx.scale * 8;
    const float ox = margin + len, oy = float(cv.height()) - margin - len;
    const vec3 axes[3] = {vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)};
    const Rgb colours[3] = {{0.95f, 0.35f, 0.3f}, {0.35f, 0.85f, 0.35f}, {0.4f, 0.55f, 1.f}};
    const char* names[3] = {"x", "y", "z"};
    // The farthest first, so the nearest ends on top.
    std::array<int, 3> order{0, 1, 2};
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return pvk::dot(axes[a], p.cam_forward) > pvk::dot(axes[b], p.cam_forward); });
    for (int a : order) {
        const float dx = pvk::dot(axes[a], p.cam_right) * len, dy = -pvk::dot(axes[a], p.cam_up) * len;
        cv.line(ox, oy, ox + dx, oy + dy, w, colours[a], 1.f);
        const float l = std::sqrt(dx * dx + dy * dy);
        const float gx = l > 0 ? dx / l : 0, gy = l > 0 ? dy / l : 0;
        const std::string name = names[a];
        tx.draw(cv, ox + dx + gx * tx.scale * 5 - 0.5f * tx.width(name), oy + dy + gy * tx.scale * 5 - 0.5f * tx.height(),
                name, colours[a]);
    }
}

}  // namespace

void contrastingRange(int id, pvk::vec3 bg, float& lo, float& hi) {
    constexpr int n = 256;
    int best0 = 0, best1 = n - 1, bestLen = 0;
    for (int i = 0; i < n;) {
        auto far = [&](int k) {
            const vec3 c = pvk::pv_colormap(id, float(k) / float(n - 1)) - bg;
            return pvk::dot(c, c) >= kLineContrast * kLineContrast;
        };
        if (!far(i)) {
            ++i;
            continue;
        }
        int e = i;
        while (e + 1 < n && far(e + 1)) ++e;
        if (e - i + 1 > bestLen) {
            bestLen = e - i + 1;
            best0 = i;
            best1 = e;
        }
        i = e + 1;
    }
    if (bestLen == 0) best0 = 0, best1 = n - 1;
    lo = float(best0) / float(n - 1);
    hi = float(best1) / float(n - 1);
}

void annotate(std::vector<std::uint8_t>& rgba, const std::vector<float>& depth, const pvk::pv_render_params& p,
              const RenderOptions& o) {
    if (!wantsAnnotations(o) || p.width < 1 || p.height < 1) return;
    Canvas cv(rgba, p.width, p.height);
    // One font unit is a pixel at 300 pixels' height, growing with the image in whole pixels.
    const Text tx{std::max(1.f, std::round(float(std::min(p.width, p.height)) / 300.f))};
    const float w = std::max(1.f, float(std::min(p.width, p.height)) / 500.f);
    const Rgb inkc = ink(p.background);
    if (o.outline) drawOutline(cv, depth, p, w, inkc);
    if (o.axes) drawAxes(cv, tx, p, 1.5f * w);
    if (o.legend) drawLegend(cv, tx, p, inkc);
}

}  // namespace pv
