// The head-up display as 2D triangles in pixel coordinates: time, force and pressure gauges, the
// briefing, the status lines and an alert, drawn by the renderer's overlay pass (text from
// stb_easy_font; no GL here).
#pragma once

#include <string>
#include <vector>

#include "render/renderer.hpp"

namespace hysim::render {

struct Rect {
  float x = 0, y = 0, w = 0, h = 0;  //!< [px] top-left corner (y down) and size
};

//! Where the gauges sit in a width x height frame [px].
struct OverlayLayout {
  Rect force_gauge;     //!< bottom left
  Rect pressure_gauge;  //!< bottom right
  float text_scale = 1.0f;
};

OverlayLayout overlay_layout(int width, int height);

struct OverlayVertex {
  float x, y;        //!< [px]
  float r, g, b, a;  //!< colour, straight alpha
};

//! Fraction [0, 1] of a gauge that a value fills (clamped; NaN and non-positive full scale give 0).
float gauge_fraction(float value, float full_scale);

//! Width [px] of a line of overlay text at `scale`.
float text_width(const std::string& text, float scale);

//! Text split at '\n' and wrapped at spaces into lines at most max_width_px wide at `scale`; what a
//! wrapped line leaves over carries on into the next line unless that one is empty (a word wider
//! than the width on its own is cut).
std::vector<std::string> wrap_lines(const std::string& text, float max_width_px, float scale);

//! One dark backdrop of the overlay with what it holds; text and gauges lie inside their backdrop.
struct OverlayBox {
  enum class Part : std::uint8_t { time, briefing, force, pressure, status, alert };
  Part part;
  Rect rect;
};

//! The backdrops the overlay draws in a width x height frame, in drawing order.
std::vector<OverlayBox> overlay_boxes(const Overlay& overlay, int width, int height);

//! Triangles (3 vertices each) of the overlay, back to front.
std::vector<OverlayVertex> build_overlay(const Overlay& overlay, int width, int height);

}  // namespace hysim::render
