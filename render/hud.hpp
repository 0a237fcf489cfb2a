// The trainee's head-up display, drawn with Dear ImGui over the endoscope frame: time, force and
// pressure gauges, the briefing, the instrument's and the fluid's status lines and an alert
// banner (a perforation also tints the view red). The layout is a pure function of the frame's size,
// the content scale and the text (tested on sizes); draw_hud turns it into ImGui draw commands.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace hysim::render {

//! How a status line is coloured: plain, a caution (amber), a danger (red).
enum class Tone : std::uint8_t { normal, caution, danger };

//! One line of the status box.
struct HudLine {
  std::string text;
  Tone tone = Tone::normal;
};

//! What the HUD shows; SI inside (the pressure is shown in mmHg).
struct Hud {
  bool visible = false;
  float elapsed_s = 0.0f;             //!< [s] session time
  float force_n = 0.0f;               //!< [N] force on the instrument
  float force_risk_n = 2.5f;          //!< [N] perforation-risk threshold: amber from here
  float force_limit_n = 3.3f;         //!< [N] the device's force limit: red from here
  float force_max_n = 4.0f;           //!< [N] full scale of the force gauge (above the limit)
  float pressure_pa = 0.0f;           //!< [Pa] distension pressure (shown in mmHg)
  float pressure_warn_pa = 13332.0f;  //!< [Pa] amber from here (the mean arterial pressure, 100 mmHg)
  float pressure_max_pa = 20000.0f;   //!< [Pa] full scale of the pressure gauge (150 mmHg)
  std::string briefing;               //!< task briefing ('\n' separates paragraphs; long lines wrap)
  std::vector<HudLine> status;        //!< the instrument, pedal, fluid and bleeding lines (bottom left)
  std::string alert;                  //!< the banner's message (empty: none)
  bool perforated = false;            //!< the wall was perforated: the banner is red and the view tinted
};

//! A screen rectangle [px]: top-left corner (y down) and size.
struct Rect {
  float x = 0, y = 0, w = 0, h = 0;
  float right() const { return x + w; }
  float bottom() const { return y + h; }
};

//! Whether two rectangles share area (touching edges do not).
bool overlaps(const Rect& a, const Rect& b);
//! Whether `inner` lies inside `outer` (edges may coincide).
bool contains(const Rect& outer, const Rect& inner);

//! The base font: ImGui's built-in ProggyClean, monospaced (every ASCII glyph 7 px wide at 13 px).
inline constexpr float kBaseFontPx = 13.0f;
inline constexpr float kGlyphAdvancePerPx = 7.0f / 13.0f;

//! Width [px] of a line of HUD text at font size font_px (the font is monospaced).
float text_width_px(const std::string& text, float font_px);

//! Text split at '\n' and wrapped at spaces into lines at most max_width_px wide at font_px; what a
//! wrapped line leaves over carries on into the next line unless that one is empty; a word wider
//! than the width alone is broken (nothing is ever drawn past the width).
std::vector<std::string> wrap_text(const std::string& text, float max_width_px, float font_px);

//! Where everything goes in a width x height frame [px] at a content scale (high-DPI: 2).
struct HudLayout {
  float font_px = kBaseFontPx;                          //!< text size
  float line_px = 15.0f;                                //!< line pitch
  float pad_px = 4.0f;                                  //!< inner padding of each box
  Rect time, briefing, alert, status, force, pressure;  //!< a box of zero size is not drawn
  float briefing_font_px = kBaseFontPx;                 //!< the briefing's text size (smaller when it is long)
  float alert_font_px = kBaseFontPx;  //!< the banner's text size (half as large again for a perforation)
  std::vector<std::string> briefing_lines, alert_lines;  //!< the wrapped text, each fits its box
  std::vector<HudLine> status_lines;                     //!< likewise
};

//! The layout of `hud` in a width x height frame at content_scale (clamped to [1, 4]): boxes that
//! do not overlap and lie inside the frame from 640x480 up, the briefing wrapped (its font shrunk
//! if it would take more than a quarter of the height).
HudLayout hud_layout(const Hud& hud, int width_px, int height_px, float content_scale);

//! The force gauge's colour band: below the perforation-risk threshold, up to the device limit, at
//! or above it.
enum class ForceBand : std::uint8_t { safe, risk, limit };
ForceBand force_band(float force_n, float risk_n, float limit_n);

//! Fraction [0, 1] of a gauge that a value fills (clamped; NaN and non-positive full scale give 0).
float gauge_fraction(float value, float full_scale);

//! The bar of a gauge box (force or pressure) [px]: below its label line, above its colour zones.
Rect gauge_bar(const Rect& gauge, const HudLayout& layout);

//! Draws `hud` laid out as `layout` into the current ImGui frame's background draw list (call
//! between ImGui::NewFrame and ImGui::Render).
void draw_hud(const Hud& hud, const HudLayout& layout);

}  // namespace hysim::render
