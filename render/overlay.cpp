#include "render/overlay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

namespace hysim::render {
namespace {

struct Rgba {
  float r, g, b, a;
};

void add_rect(std::vector<OverlayVertex>& out, const Rect& q, const Rgba& c) {
  const OverlayVertex v0{q.x, q.y, c.r, c.g, c.b, c.a}, v1{q.x + q.w, q.y, c.r, c.g, c.b, c.a},
      v2{q.x + q.w, q.y + q.h, c.r, c.g, c.b, c.a}, v3{q.x, q.y + q.h, c.r, c.g, c.b, c.a};
  out.insert(out.end(), {v0, v1, v2, v0, v2, v3});
}

void add_frame(std::vector<OverlayVertex>& out, const Rect& q, const Rgba& c) {
  add_rect(out, {q.x - 1, q.y - 1, q.w + 2, 1}, c);
  add_rect(out, {q.x - 1, q.y + q.h, q.w + 2, 1}, c);
  add_rect(out, {q.x - 1, q.y, 1, q.h}, c);
  add_rect(out, {q.x + q.w, q.y, 1, q.h}, c);
}

// One line of text at (x, y) [px], scaled; stb_easy_font emits quads of 4 vertices, 16 bytes each.
void add_text(std::vector<OverlayVertex>& out, float x, float y, float scale, const std::string& text, const Rgba& c) {
  static thread_local std::vector<char> buffer(64 * 1024);
  std::string s = text;
  unsigned char colour[4] = {255, 255, 255, 255};
  const int quads = stb_easy_font_print(0.0f, 0.0f, s.data(), colour, buffer.data(), static_cast<int>(buffer.size()));
  for (int q = 0; q < quads; ++q) {
    float p[4][2];
    for (int k = 0; k < 4; ++k) {
      float xy[2];
      std::memcpy(xy, buffer.data() + (4 * q + k) * 16, sizeof xy);
      p[k][0] = x + scale * xy[0];
      p[k][1] = y + scale * xy[1];
    }
    const OverlayVertex v[4] = {{p[0][0], p[0][1], c.r, c.g, c.b, c.a},
                                {p[1][0], p[1][1], c.r, c.g, c.b, c.a},
                                {p[2][0], p[2][1], c.r, c.g, c.b, c.a},
                                {p[3][0], p[3][1], c.r, c.g, c.b, c.a}};
    out.insert(out.end(), {v[0], v[1], v[2], v[0], v[2], v[3]});
  }
}

// Green below 60 % of full scale, amber to 85 %, red above: the same bands for force and pressure.
Rgba gauge_colour(float fraction) {
  if (fraction < 0.60f) return {0.25f, 0.85f, 0.35f, 1.0f};
  if (fraction < 0.85f) return {0.95f, 0.75f, 0.15f, 1.0f};
  return {0.95f, 0.20f, 0.15f, 1.0f};
}

float text_width(const std::string& text, float scale) {
  std::string copy = text;
  return static_cast<float>(stb_easy_font_width(copy.data())) * scale;
}

// A framed bar with its label above; the label is right-aligned for gauges on the right half.
void add_gauge(std::vector<OverlayVertex>& out, const Rect& g, float fraction, const std::string& label, float scale,
               bool right_aligned) {
  add_rect(out, {g.x - 4, g.y - 14 * scale - 4, g.w + 8, g.h + 14 * scale + 8}, {0.0f, 0.0f, 0.0f, 0.55f});
  add_frame(out, g, {0.8f, 0.8f, 0.8f, 1.0f});
  add_rect(out, {g.x, g.y, g.w * fraction, g.h}, gauge_colour(fraction));
  const float x = right_aligned ? g.x + g.w - text_width(label, scale) : g.x;
  add_text(out, x, g.y - 12 * scale, scale, label, {1.0f, 1.0f, 1.0f, 1.0f});
}

}  // namespace

OverlayLayout overlay_layout(int width, int height) {
  OverlayLayout layout;
  const float w = static_cast<float>(width), h = static_cast<float>(height);
  layout.text_scale = std::max(1.0f, std::round(std::min(w, h) / 320.0f));
  const float gauge_w = std::round(0.22f * w), gauge_h = std::round(5.0f * layout.text_scale + 4.0f);
  const float margin = std::round(0.02f * std::min(w, h)) + 4.0f;
  layout.force_gauge = {margin, h - margin - gauge_h, gauge_w, gauge_h};
  layout.pressure_gauge = {w - margin - gauge_w, h - margin - gauge_h, gauge_w, gauge_h};
  return layout;
}

float gauge_fraction(float value, float full_scale) {
  if (!std::isfinite(value) || !std::isfinite(full_scale) || full_scale <= 0.0f) return 0.0f;
  return std::clamp(value / full_scale, 0.0f, 1.0f);
}

std::vector<OverlayVertex> build_overlay(const Overlay& overlay, int width, int height) {
  std::vector<OverlayVertex> out;
  if (!overlay.visible) return out;
  const OverlayLayout layout = overlay_layout(width, height);
  const float s = layout.text_scale;
  char line[96];
  // Elapsed time, top left.
  const int total = std::isfinite(overlay.elapsed_s) ? static_cast<int>(std::max(0.0f, overlay.elapsed_s)) : 0;
  std::snprintf(line, sizeof line, "TIME %02d:%02d", total / 60, total % 60);
  add_rect(out, {6, 6, 70 * s, 14 * s}, {0.0f, 0.0f, 0.0f, 0.55f});
  add_text(out, 10, 9, s, line, {1.0f, 1.0f, 1.0f, 1.0f});
  // Gauges, bottom corners.
  std::snprintf(line, sizeof line, "FORCE %.2f N", static_cast<double>(overlay.force_n));
  add_gauge(out, layout.force_gauge, gauge_fraction(overlay.force_n, overlay.force_max_n), line, s, false);
  const double mmhg = static_cast<double>(overlay.pressure_pa) / 133.322;
  std::snprintf(line, sizeof line, "PRESSURE %.0f mmHg", mmhg);
  add_gauge(out, layout.pressure_gauge, gauge_fraction(overlay.pressure_pa, overlay.pressure_max_pa), line, s, true);
  // Briefing, top right, one text line per '\n'.
  float y = 9;
  std::size_t start = 0;
  while (start < overlay.briefing.size()) {
    std::size_t end = overlay.briefing.find('\n', start);
    if (end == std::string::npos) end = overlay.briefing.size();
    const std::string text = overlay.briefing.substr(start, end - start);
    const float text_w = text_width(text, s);
    const float x = static_cast<float>(width) - 10 - text_w;
    add_rect(out, {x - 4, y - 3, text_w + 8, 12 * s}, {0.0f, 0.0f, 0.0f, 0.55f});
    add_text(out, x, y, s, text, {1.0f, 0.95f, 0.8f, 1.0f});
    y += 12 * s;
    start = end + 1;
  }
  return out;
}

}  // namespace hysim::render
