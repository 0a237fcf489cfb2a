// The head-up display as 2D triangles in pixel coordinates: time, force and pressure gauges and the
// briefing, drawn by the renderer's overlay pass (text from stb_easy_font; no GL here).
#pragma once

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

//! Triangles (3 vertices each) of the overlay, back to front.
std::vector<OverlayVertex> build_overlay(const Overlay& overlay, int width, int height);

}  // namespace hysim::render
