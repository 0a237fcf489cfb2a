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

constexpr Rgba kBackdrop{0.0f, 0.0f, 0.0f, 0.55f};
constexpr Rgba kWhite{1.0f, 1.0f, 1.0f, 1.0f};

// What the overlay draws, in order: filled rectangles, one-pixel frames and text lines; and the
// backdrops that bound them.
struct Op {
  enum class Kind : std::uint8_t { rect, frame, text } kind;
  Rect rect;  // text: x, y of the line
  Rgba colour;
  std::string text;
};

struct Layout {
  std::vector<Op> ops;
  std::vector<OverlayBox> boxes;
  float scale = 1.0f;

  void box(OverlayBox::Part part, const Rect& r, const Rgba& c) {
    boxes.push_back({part, r});
    ops.push_back({Op::Kind::rect, r, c, {}});
  }
  void rect(const Rect& r, const Rgba& c) { ops.push_back({Op::Kind::rect, r, c, {}}); }
  void frame(const Rect& r, const Rgba& c) { ops.push_back({Op::Kind::frame, r, c, {}}); }
  void text(float x, float y, const std::string& t, const Rgba& c) {
    ops.push_back({Op::Kind::text, {x, y, 0, 0}, c, t});
  }

  // A framed bar with its label above; the label is right-aligned for gauges on the right half.
  void gauge(OverlayBox::Part part, const Rect& g, float fraction, const std::string& label, bool right_aligned) {
    const float s = scale;
    box(part, {g.x - 4, g.y - 14 * s - 4, g.w + 8, g.h + 14 * s + 8}, kBackdrop);
    frame(g, {0.8f, 0.8f, 0.8f, 1.0f});
    rect({g.x, g.y, g.w * fraction, g.h}, gauge_colour(fraction));
    const float x = right_aligned ? g.x + g.w - text_width(label, s) : g.x;
    text(x, g.y - 12 * s, label, kWhite);
  }
  // One text line on its own backdrop, 12 px (scaled) high, with its top-left text origin at (x, y).
  void line(OverlayBox::Part part, float x, float y, const std::string& t, const Rgba& backdrop, const Rgba& colour) {
    box(part, {x - 4, y - 3, text_width(t, scale) + 8, 12 * scale}, backdrop);
    text(x, y, t, colour);
  }
};

Layout lay_out(const Overlay& overlay, int width, int height) {
  Layout out;
  if (!overlay.visible) return out;
  const OverlayLayout layout = overlay_layout(width, height);
  const float s = layout.text_scale, w = static_cast<float>(width);
  out.scale = s;
  char line[96];
  // Elapsed time, top left.
  const int total = std::isfinite(overlay.elapsed_s) ? static_cast<int>(std::max(0.0f, overlay.elapsed_s)) : 0;
  std::snprintf(line, sizeof line, "TIME %02d:%02d", total / 60, total % 60);
  const Rect time_box{6, 6, 70 * s, 14 * s};
  out.box(OverlayBox::Part::time, time_box, kBackdrop);
  out.text(10, 9, line, kWhite);
  // Gauges, bottom corners.
  std::snprintf(line, sizeof line, "FORCE %.2f N", static_cast<double>(overlay.force_n));
  out.gauge(OverlayBox::Part::force, layout.force_gauge, gauge_fraction(overlay.force_n, overlay.force_max_n), line,
            false);
  const double mmhg = static_cast<double>(overlay.pressure_pa) / 133.322;
  std::snprintf(line, sizeof line, "PRESSURE %.0f mmHg", mmhg);
  out.gauge(OverlayBox::Part::pressure, layout.pressure_gauge,
            gauge_fraction(overlay.pressure_pa, overlay.pressure_max_pa), line, true);
  // Briefing, top right, right of the time, one text line per '\n', long lines wrapped.
  const float briefing_left = time_box.x + time_box.w + 8;
  float y = 9;
  for (const std::string& text : wrap_lines(overlay.briefing, w - 10 - briefing_left, s)) {
    out.line(OverlayBox::Part::briefing, w - 10 - text_width(text, s), y, text, kBackdrop, {1.0f, 0.95f, 0.8f, 1.0f});
    y += 12 * s;
  }
  // Status lines, then the alert, bottom left above the force gauge (its backdrop's top less 4 px).
  const Rect& g = layout.force_gauge;
  const float max_w = w - 2 * g.x;
  const std::vector<std::string> status = [&] {
    std::vector<std::string> lines;
    for (const std::string& l : overlay.status)
      for (std::string& wrapped : wrap_lines(l, max_w, s)) lines.push_back(std::move(wrapped));
    return lines;
  }();
  const std::vector<std::string> alert = wrap_lines(overlay.alert, max_w, s);
  float bottom = g.y - 14 * s - 8;  // the next line's backdrop ends here
  for (std::size_t i = status.size(); i-- > 0;) {
    out.line(OverlayBox::Part::status, g.x, bottom + 3 - 12 * s, status[i], kBackdrop, {0.85f, 0.95f, 1.0f, 1.0f});
    bottom -= 12 * s;
  }
  if (!status.empty()) bottom -= 4;
  for (std::size_t i = alert.size(); i-- > 0;) {
    out.line(OverlayBox::Part::alert, g.x, bottom + 3 - 12 * s, alert[i], {0.80f, 0.05f, 0.05f, 0.90f}, kWhite);
    bottom -= 12 * s;
  }
  return out;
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

float text_width(const std::string& text, float scale) {
  std::string copy = text;
  return static_cast<float>(stb_easy_font_width(copy.data())) * scale;
}

namespace {

// Greedy: words onto the line while it fits; a word alone too wide is cut where it stops fitting.
std::vector<std::string> wrap_one(const std::string& text, float max_width_px, float scale) {
  std::vector<std::string> lines;
  std::string current;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t word_end = text.find(' ', at);
    if (word_end == std::string::npos) word_end = text.size();
    const std::string word = text.substr(at, word_end - at);
    const std::string joined = current.empty() ? word : current + " " + word;
    if (text_width(joined, scale) <= max_width_px || (current.empty() && word.empty())) {
      current = joined;
    } else if (!current.empty()) {
      lines.push_back(current);
      current.clear();
      continue;  // the word starts the next line
    } else {
      std::size_t n = word.size();
      while (n > 1 && text_width(word.substr(0, n), scale) > max_width_px) --n;
      lines.push_back(word.substr(0, n));
      at += n;
      continue;
    }
    at = word_end + 1;
  }
  if (!current.empty()) lines.push_back(current);
  return lines;
}

}  // namespace

std::vector<std::string> wrap_lines(const std::string& text, float max_width_px, float scale) {
  // Source lines in order; one too wide is wrapped and the words of its last piece carry on into
  // the next source line (a paragraph written with line breaks reflows; an empty line ends it).
  std::vector<std::string> source;
  for (std::size_t start = 0; start < text.size();) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    source.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  std::vector<std::string> lines;
  std::string carry;
  for (std::size_t i = 0; i < source.size(); ++i) {
    const std::string line = carry.empty() ? source[i] : source[i].empty() ? carry : carry + " " + source[i];
    carry.clear();
    std::vector<std::string> pieces = wrap_one(line, max_width_px, scale);
    if (pieces.empty()) pieces.emplace_back();  // an empty line stays (a gap between paragraphs)
    if (pieces.size() > 1 && i + 1 < source.size() && !source[i + 1].empty()) {
      carry = pieces.back();
      pieces.pop_back();
    }
    lines.insert(lines.end(), pieces.begin(), pieces.end());
  }
  if (!carry.empty()) lines.push_back(carry);
  return lines;
}

std::vector<OverlayBox> overlay_boxes(const Overlay& overlay, int width, int height) {
  return lay_out(overlay, width, height).boxes;
}

std::vector<OverlayVertex> build_overlay(const Overlay& overlay, int width, int height) {
  std::vector<OverlayVertex> out;
  const Layout layout = lay_out(overlay, width, height);
  for (const Op& op : layout.ops) {
    switch (op.kind) {
      case Op::Kind::rect:
        add_rect(out, op.rect, op.colour);
        break;
      case Op::Kind::frame:
        add_frame(out, op.rect, op.colour);
        break;
      case Op::Kind::text:
        add_text(out, op.rect.x, op.rect.y, layout.scale, op.text, op.colour);
        break;
    }
  }
  return out;
}

}  // namespace hysim::render
