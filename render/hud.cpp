#include "render/hud.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hysim::render {

bool overlaps(const Rect& a, const Rect& b) {
  if (a.w <= 0 || a.h <= 0 || b.w <= 0 || b.h <= 0) return false;
  return a.x < b.right() && b.x < a.right() && a.y < b.bottom() && b.y < a.bottom();
}

bool contains(const Rect& outer, const Rect& inner) {
  constexpr float kSlackPx = 1e-3f;
  return inner.x >= outer.x - kSlackPx && inner.y >= outer.y - kSlackPx && inner.right() <= outer.right() + kSlackPx &&
         inner.bottom() <= outer.bottom() + kSlackPx;
}

float text_width_px(const std::string& text, float font_px) {
  return static_cast<float>(text.size()) * kGlyphAdvancePerPx * font_px;
}

namespace {

// Greedy word wrap of one line; a word longer than a line is broken at the width.
std::vector<std::string> wrap_line(const std::string& paragraph, std::size_t max_chars) {
  std::vector<std::string> lines;
  std::string line;
  std::size_t i = 0;
  while (i < paragraph.size()) {
    const std::size_t word_end = std::min(paragraph.find(' ', i), paragraph.size());
    std::string word = paragraph.substr(i, word_end - i);
    i = word_end + 1;
    if (word.empty()) continue;
    const std::size_t need = line.empty() ? word.size() : line.size() + 1 + word.size();
    if (need <= max_chars) {
      line += (line.empty() ? "" : " ") + word;
      continue;
    }
    if (!line.empty()) lines.push_back(line), line.clear();
    while (word.size() > max_chars) lines.push_back(word.substr(0, max_chars)), word.erase(0, max_chars);
    line = word;
  }
  lines.push_back(line);
  return lines;
}

}  // namespace

std::vector<std::string> wrap_text(const std::string& text, float max_width_px, float font_px) {
  const float advance = kGlyphAdvancePerPx * font_px;
  const std::size_t max_chars =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(max_width_px / advance + 1e-4f)));
  std::vector<std::string> given;  // the text's own lines
  for (std::size_t start = 0;;) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    given.push_back(text.substr(start, end - start));
    if (end >= text.size()) break;
    start = end + 1;
  }
  // A case's briefing is written with line breaks in its TOML: what a wrapped line leaves over
  // carries on into the next line (unless that one is empty, a paragraph break), rather than
  // leaving a word on a line of its own.
  std::vector<std::string> lines;
  std::string carry;
  for (std::size_t k = 0; k < given.size(); ++k) {
    const std::string line = carry.empty() ? given[k] : given[k].empty() ? carry : carry + " " + given[k];
    carry.clear();
    std::vector<std::string> wrapped = wrap_line(line, max_chars);
    const bool next_continues = k + 1 < given.size() && !given[k + 1].empty();
    if (wrapped.size() > 1 && next_continues) {
      carry = wrapped.back();
      wrapped.pop_back();
    }
    lines.insert(lines.end(), wrapped.begin(), wrapped.end());
  }
  return lines;
}

namespace {

float lines_height(std::size_t lines, float line_px, float pad_px) {
  return static_cast<float>(lines) * line_px + 2.0f * pad_px;
}

float widest(const std::vector<std::string>& lines, float font_px) {
  float w = 0.0f;
  for (const std::string& l : lines) w = std::max(w, text_width_px(l, font_px));
  return w;
}

// Gauge text at the widest it gets: "FORCE 12.34 N" / "PRESSURE 150 mmHg" and a bar below.
constexpr std::size_t kGaugeChars = 24;

}  // namespace

HudLayout hud_layout(const Hud& hud, int width_px, int height_px, float content_scale) {
  HudLayout l;
  const float w = static_cast<float>(std::max(width_px, 1)), h = static_cast<float>(std::max(height_px, 1));
  const float s = std::isfinite(content_scale) ? std::clamp(content_scale, 1.0f, 4.0f) : 1.0f;
  // Text grows with the frame (in logical pixels: the frame over the scale), in half steps of the
  // base font: 13 px at 640x480, 26 px from 1280x960.
  const float grow = std::clamp(std::floor(2.0f * std::min(w / s / 640.0f, h / s / 480.0f)) / 2.0f, 1.0f, 2.0f);
  l.font_px = std::round(kBaseFontPx * s * grow);
  l.line_px = std::round(l.font_px * 1.2f);
  l.pad_px = std::round(0.35f * l.font_px);
  const float margin = std::round(0.5f * l.font_px);

  // Top left: the time, wide enough for 999:59.
  l.time = {margin, margin, text_width_px("000:00", l.font_px) + 2.0f * l.pad_px, lines_height(1, l.line_px, l.pad_px)};
  float top = l.time.bottom();

  // Top, right of the time: the briefing, wrapped; its font shrinks until it takes at most a
  // quarter of the height (never below 10 px x scale; then it takes what it needs).
  if (!hud.briefing.empty()) {
    const float x = l.time.right() + margin, box_w = w - margin - x;
    float font = l.font_px;
    for (;;) {
      const float pad = std::round(0.35f * font);
      l.briefing_lines = wrap_text(hud.briefing, box_w - 2.0f * pad, font);
      const float box_h = lines_height(l.briefing_lines.size(), std::round(1.2f * font), pad);
      if (box_h <= 0.25f * h || font <= 10.0f * s) {
        l.briefing_font_px = font;
        l.briefing = {x, margin, box_w, box_h};
        break;
      }
      font = std::max(10.0f * s, std::round(font * 0.85f));
    }
    top = std::max(top, l.briefing.bottom());
  }

  // Below the top band, centred: the alert banner.
  if (!hud.alert.empty()) {
    // A perforation's banner is half as large again: it must not be missed.
    l.alert_font_px = hud.perforated ? std::round(1.5f * l.font_px) : l.font_px;
    const float line = std::round(1.2f * l.alert_font_px);
    l.alert_lines = wrap_text(hud.alert, w - 2.0f * margin - 2.0f * l.pad_px, l.alert_font_px);
    const float box_w = widest(l.alert_lines, l.alert_font_px) + 2.0f * l.pad_px;
    l.alert = {std::round(0.5f * (w - box_w)), top + margin, box_w, lines_height(l.alert_lines.size(), line, l.pad_px)};
  }

  // Bottom corners: force (left) and pressure (right), each in its half of the width.
  const float column_w = std::floor(0.5f * (w - 3.0f * margin));
  const float gauge_w = std::min(column_w, text_width_px(std::string(kGaugeChars, ' '), l.font_px) + 2.0f * l.pad_px);
  const float gauge_h = l.line_px + 0.8f * l.line_px + 3.0f * l.pad_px;
  l.force = {margin, h - margin - gauge_h, gauge_w, gauge_h};
  l.pressure = {w - margin - gauge_w, h - margin - gauge_h, gauge_w, gauge_h};

  // Above the force gauge: the status lines, wrapped to the column.
  if (!hud.status.empty()) {
    for (const HudLine& line : hud.status)
      for (std::string& part : wrap_text(line.text, column_w - 2.0f * l.pad_px, l.font_px))
        l.status_lines.push_back({std::move(part), line.tone});
    float box_w = 0.0f;
    for (const HudLine& line : l.status_lines) box_w = std::max(box_w, text_width_px(line.text, l.font_px));
    box_w += 2.0f * l.pad_px;
    const float box_h = lines_height(l.status_lines.size(), l.line_px, l.pad_px);
    l.status = {margin, l.force.y - margin - box_h, box_w, box_h};
  }
  return l;
}

Rect gauge_bar(const Rect& g, const HudLayout& l) {
  const float x0 = g.x + l.pad_px, x1 = g.right() - l.pad_px;
  const float y0 = g.y + 2.0f * l.pad_px + l.line_px, y1 = g.bottom() - l.pad_px;
  const float zone_h = std::max(2.0f, 0.22f * (y1 - y0));
  return {x0, y0, x1 - x0, y1 - zone_h - y0};
}

ForceBand force_band(float force_n, float risk_n, float limit_n) {
  if (!(force_n >= 0.0f)) return ForceBand::safe;  // NaN shows as nothing
  if (force_n >= limit_n) return ForceBand::limit;
  if (force_n >= risk_n) return ForceBand::risk;
  return ForceBand::safe;
}

float gauge_fraction(float value, float full_scale) {
  if (!(full_scale > 0.0f) || !(value > 0.0f)) return 0.0f;
  return std::min(value / full_scale, 1.0f);
}

namespace {

constexpr float kPaPerMmHg = 133.322f;

ImU32 rgba(float r, float g, float b, float a) { return ImGui::ColorConvertFloat4ToU32(ImVec4(r, g, b, a)); }
ImU32 backdrop() { return rgba(0.0f, 0.0f, 0.0f, 0.62f); }
ImU32 text_colour(Tone tone) {
  switch (tone) {
    case Tone::caution:
      return rgba(1.0f, 0.78f, 0.25f, 1.0f);
    case Tone::danger:
      return rgba(1.0f, 0.32f, 0.28f, 1.0f);
    case Tone::normal:
      break;
  }
  return rgba(0.92f, 0.92f, 0.92f, 1.0f);
}
ImU32 band_colour(ForceBand band, float alpha) {
  switch (band) {
    case ForceBand::risk:
      return rgba(1.0f, 0.70f, 0.10f, alpha);
    case ForceBand::limit:
      return rgba(0.95f, 0.15f, 0.12f, alpha);
    case ForceBand::safe:
      break;
  }
  return rgba(0.25f, 0.80f, 0.35f, alpha);
}

ImVec2 at(float x, float y) { return ImVec2(x, y); }

void box(ImDrawList* dl, const Rect& r, ImU32 fill) {
  dl->AddRectFilled(at(r.x, r.y), at(r.right(), r.bottom()), fill, 0.25f * std::min(r.h, 8.0f));
}

void text(ImDrawList* dl, float font_px, float x, float y, ImU32 colour, const std::string& t) {
  dl->AddText(ImGui::GetFont(), font_px, at(x, y), colour, t.c_str(), t.c_str() + t.size());
}

// A horizontal gauge: label line, then the bar with its colour zones underneath and tick marks.
struct Zone {
  float from, to;  // fraction of full scale
  ForceBand band;
};
void gauge(ImDrawList* dl, const HudLayout& l, const Rect& r, const std::string& label, float fraction, ImU32 fill,
           const std::vector<Zone>& zones) {
  box(dl, r, backdrop());
  text(dl, l.font_px, r.x + l.pad_px, r.y + l.pad_px, text_colour(Tone::normal), label);
  const Rect bar = gauge_bar(r, l);
  const float x0 = bar.x, x1 = bar.right(), y0 = bar.y, y1 = r.bottom() - l.pad_px, zone_h = y1 - bar.bottom();
  dl->AddRectFilled(at(x0, y0), at(x1, y1 - zone_h), rgba(0.18f, 0.18f, 0.20f, 1.0f));
  for (const Zone& z : zones)
    dl->AddRectFilled(at(x0 + z.from * (x1 - x0), y1 - zone_h), at(x0 + z.to * (x1 - x0), y1),
                      band_colour(z.band, 0.85f));
  if (fraction > 0.0f) dl->AddRectFilled(at(x0, y0), at(x0 + fraction * (x1 - x0), y1 - zone_h), fill);
  for (std::size_t i = 1; i < zones.size(); ++i) {
    const float x = x0 + zones[i].from * (x1 - x0);
    dl->AddLine(at(x, y0), at(x, y1), rgba(1.0f, 1.0f, 1.0f, 0.8f), 1.0f);
  }
}

}  // namespace

void draw_hud(const Hud& hud, const HudLayout& l) {
  if (!hud.visible) return;
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const ImVec2 size = ImGui::GetIO().DisplaySize;
  // A perforation tints the view red and darkens its edges to red (a vignette).
  if (hud.perforated) {
    dl->AddRectFilled(at(0, 0), size, rgba(0.8f, 0.0f, 0.0f, 0.16f));
    const float band = 0.18f * std::min(size.x, size.y);
    const ImU32 red = rgba(0.85f, 0.0f, 0.0f, 0.55f), clear = rgba(0.85f, 0.0f, 0.0f, 0.0f);
    dl->AddRectFilledMultiColor(at(0, 0), at(size.x, band), red, red, clear, clear);
    dl->AddRectFilledMultiColor(at(0, size.y - band), size, clear, clear, red, red);
    dl->AddRectFilledMultiColor(at(0, 0), at(band, size.y), red, clear, clear, red);
    dl->AddRectFilledMultiColor(at(size.x - band, 0), size, clear, red, red, clear);
  }
  // Time.
  box(dl, l.time, backdrop());
  const int t = std::max(0, static_cast<int>(std::isfinite(hud.elapsed_s) ? hud.elapsed_s : 0.0f));
  char clock[16];
  std::snprintf(clock, sizeof clock, "%02d:%02d", std::min(t / 60, 999), t % 60);
  text(dl, l.font_px, l.time.x + l.pad_px, l.time.y + l.pad_px, text_colour(Tone::normal), clock);
  // Briefing.
  if (l.briefing.w > 0) {
    box(dl, l.briefing, backdrop());
    const float pad = std::round(0.35f * l.briefing_font_px), line = std::round(1.2f * l.briefing_font_px);
    for (std::size_t i = 0; i < l.briefing_lines.size(); ++i)
      text(dl, l.briefing_font_px, l.briefing.x + pad, l.briefing.y + pad + static_cast<float>(i) * line,
           rgba(0.85f, 0.92f, 1.0f, 1.0f), l.briefing_lines[i]);
  }
  // Alert banner: red for a perforation or a stop, amber for a warning.
  if (l.alert.w > 0) {
    box(dl, l.alert, hud.perforated ? rgba(0.75f, 0.02f, 0.02f, 0.92f) : rgba(0.45f, 0.25f, 0.0f, 0.88f));
    const float line = std::round(1.2f * l.alert_font_px);
    for (std::size_t i = 0; i < l.alert_lines.size(); ++i)
      text(dl, l.alert_font_px, l.alert.x + l.pad_px, l.alert.y + l.pad_px + static_cast<float>(i) * line,
           rgba(1.0f, 1.0f, 1.0f, 1.0f), l.alert_lines[i]);
  }
  // Status lines.
  if (l.status.w > 0) {
    box(dl, l.status, backdrop());
    for (std::size_t i = 0; i < l.status_lines.size(); ++i)
      text(dl, l.font_px, l.status.x + l.pad_px, l.status.y + l.pad_px + static_cast<float>(i) * l.line_px,
           text_colour(l.status_lines[i].tone), l.status_lines[i].text);
  }
  // Force: green below the perforation-risk threshold, amber to the device limit, red beyond.
  const float full_n = std::max(hud.force_max_n, hud.force_limit_n);
  const float risk = gauge_fraction(hud.force_risk_n, full_n), limit = gauge_fraction(hud.force_limit_n, full_n);
  const ForceBand band = force_band(hud.force_n, hud.force_risk_n, hud.force_limit_n);
  char force[48];
  std::snprintf(force, sizeof force, "FORCE %.2f N", std::isfinite(hud.force_n) ? hud.force_n : 0.0f);
  gauge(dl, l, l.force, force, gauge_fraction(hud.force_n, full_n), band_colour(band, 1.0f),
        {{0.0f, risk, ForceBand::safe}, {risk, limit, ForceBand::risk}, {limit, 1.0f, ForceBand::limit}});
  // Pressure [mmHg]: amber above the warning level (the mean arterial pressure).
  const float warn = gauge_fraction(hud.pressure_warn_pa, hud.pressure_max_pa);
  const bool high = hud.pressure_pa >= hud.pressure_warn_pa;
  char pressure[48];
  std::snprintf(pressure, sizeof pressure, "PRESSURE %.0f mmHg",
                std::isfinite(hud.pressure_pa) ? hud.pressure_pa / kPaPerMmHg : 0.0f);
  gauge(dl, l, l.pressure, pressure, gauge_fraction(hud.pressure_pa, hud.pressure_max_pa),
        high ? band_colour(ForceBand::risk, 1.0f) : rgba(0.35f, 0.65f, 1.0f, 1.0f),
        {{0.0f, warn, ForceBand::safe}, {warn, 1.0f, ForceBand::risk}});
}

}  // namespace hysim::render
