// The HUD's layout without GL: from 640x480 to 4K and at high-DPI scales, every box lies inside
// the frame and clear of every other, every wrapped line fits its box and no word is lost; the
// monospaced measure matches Dear ImGui's own font; the force gauge's bands follow the
// perforation-risk threshold and the device limit.
#include "render/hud.hpp"

#include <gtest/gtest.h>
#include <imgui.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace hysim::render {
namespace {

std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string all;
  for (const std::string& l : lines) all += l + " ";
  return all;
}

Hud busy_hud() {
  Hud hud;
  hud.visible = true;
  hud.elapsed_s = 6000.0f;
  hud.briefing =
      "Inspect the cavity systematically: find both tubal ostia, then the fundus, the anterior and the posterior "
      "walls.\nDescribe the polyp at the right cornu (size, base, vascular pattern) and keep the distension pressure "
      "below the mean arterial pressure throughout the procedure.";
  hud.status = {{"LOOP ELECTRODE  CUT", Tone::caution},
                {"EXT 12.3 mm  REMOVED 34.5 %  CHIPS 3", Tone::normal},
                {"glycine-1.5  DEFICIT 1234 mL  (warn 750, stop 1000)", Tone::danger},
                {"BLEEDERS 2 open, 1 bleeding  VIEW 40 %", Tone::caution}};
  hud.alert = "PERFORATION at 01:05: the scope went through the uterine wall";
  hud.perforated = true;
  return hud;
}

TEST(Hud, NothingOverlapsOrClipsFrom640x480UpAndAtHighDpi) {
  const Hud hud = busy_hud();
  const std::pair<int, int> sizes[] = {{640, 480},   {800, 600},   {1024, 768}, {1280, 1024},
                                       {1920, 1080}, {2560, 1440}, {3840, 2160}};
  for (const auto& [w, h] : sizes)
    for (const float scale : {1.0f, 1.5f, 2.0f}) {
      // A high-DPI scale comes with that many more pixels: at least 640x480 logical pixels.
      if (static_cast<float>(w) < 640.0f * scale || static_cast<float>(h) < 480.0f * scale) continue;
      SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + " scale " + std::to_string(scale));
      const HudLayout l = hud_layout(hud, w, h, scale);
      const Rect frame{0, 0, static_cast<float>(w), static_cast<float>(h)};
      const std::vector<const Rect*> boxes = {&l.time, &l.briefing, &l.alert, &l.status, &l.force, &l.pressure};
      for (const Rect* b : boxes) {
        EXPECT_GT(b->w, 0.0f);
        EXPECT_TRUE(contains(frame, *b)) << b->x << "," << b->y << " " << b->w << "x" << b->h;
      }
      for (std::size_t i = 0; i < boxes.size(); ++i)
        for (std::size_t j = i + 1; j < boxes.size(); ++j)
          EXPECT_FALSE(overlaps(*boxes[i], *boxes[j])) << i << " " << j;
      // Every line fits inside its box; the briefing keeps every word.
      for (const std::string& line : l.briefing_lines)
        EXPECT_LE(text_width_px(line, l.briefing_font_px),
                  l.briefing.w - 2.0f * std::round(0.35f * l.briefing_font_px));
      for (const std::string& line : l.alert_lines)
        EXPECT_LE(text_width_px(line, l.alert_font_px), l.alert.w - 2 * l.pad_px);
      EXPECT_GT(l.alert_font_px, l.font_px) << "a perforation's banner is larger";
      for (const HudLine& line : l.status_lines)
        EXPECT_LE(text_width_px(line.text, l.font_px), l.status.w - 2 * l.pad_px);
      EXPECT_EQ(words(joined(l.briefing_lines)), words(hud.briefing));
      EXPECT_EQ(l.status.h, static_cast<float>(l.status_lines.size()) * l.line_px + 2 * l.pad_px);
      // The briefing box is as tall as its lines.
      EXPECT_GE(l.briefing.h, static_cast<float>(l.briefing_lines.size()) * std::round(1.2f * l.briefing_font_px));
    }
}

TEST(Hud, TextGrowsWithTheFrameAndTheContentScale) {
  const Hud hud = busy_hud();
  EXPECT_EQ(hud_layout(hud, 640, 480, 1.0f).font_px, 13.0f);
  EXPECT_EQ(hud_layout(hud, 1280, 1024, 1.0f).font_px, 26.0f);
  EXPECT_EQ(hud_layout(hud, 640, 480, 2.0f).font_px, 26.0f);
  EXPECT_EQ(hud_layout(hud, 640, 480, 0.5f).font_px, 13.0f) << "scale clamped to [1, 4]";
}

TEST(Hud, WrappingKeepsEveryWordAndHonoursTheWidth) {
  const std::string text = "one two three\n\nfour fivesixseveneightnineteneleven twelve";
  const auto lines = wrap_text(text, 10 * 7.0f, 13.0f);  // 10 characters
  for (const std::string& l : lines) EXPECT_LE(l.size(), 10u) << l;
  EXPECT_EQ(lines[0], "one two");
  EXPECT_EQ(lines[1], "three");
  EXPECT_EQ(lines[2], "") << "an empty paragraph stays";
  std::string all;
  for (const std::string& l : lines) all += l;
  EXPECT_NE(all.find("fivesixseveneightnineteneleven"), std::string::npos) << "broken at the width, not lost";
  EXPECT_EQ(lines[3], "four") << "the long word starts its own line";
  EXPECT_EQ(lines[4], "fivesixsev");
  // A wrapped line's leftover carries on into the next line, not a line of its own.
  EXPECT_EQ(wrap_text("aaaa bbbb cc\ndd ee", 10 * 7.0f, 13.0f), (std::vector<std::string>{"aaaa bbbb", "cc dd ee"}));
}

// The layout measures text as monospaced ProggyClean; ImGui's own font agrees at every size.
TEST(Hud, TheMonospacedMeasureIsImGuisFont) {
  ImGuiContext* context = ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
  ImFont* font = io.Fonts->Fonts[0];
  for (const float px : {13.0f, 19.5f, 26.0f})
    for (const std::string text : {"00:00", "FORCE 2.50 N", "PERFORATION at 01:05: the scope went through"}) {
      const ImVec2 size = font->CalcTextSizeA(px, 1e9f, 0.0f, text.c_str(), text.c_str() + text.size());
      EXPECT_NEAR(size.x, text_width_px(text, px), 0.01f * px) << text << " at " << px;
    }
  ImGui::DestroyContext(context);
}

TEST(Hud, ForceBandsFollowTheRiskThresholdAndTheDeviceLimit) {
  EXPECT_EQ(force_band(0.0f, 2.5f, 3.3f), ForceBand::safe);
  EXPECT_EQ(force_band(2.49f, 2.5f, 3.3f), ForceBand::safe);
  EXPECT_EQ(force_band(2.5f, 2.5f, 3.3f), ForceBand::risk);
  EXPECT_EQ(force_band(3.29f, 2.5f, 3.3f), ForceBand::risk);
  EXPECT_EQ(force_band(3.3f, 2.5f, 3.3f), ForceBand::limit);
  EXPECT_EQ(force_band(9.0f, 2.5f, 3.3f), ForceBand::limit);
  EXPECT_EQ(force_band(std::nanf(""), 2.5f, 3.3f), ForceBand::safe);
  // The default full scale leaves the red band visible above the limit.
  const Hud hud;
  EXPECT_LT(gauge_fraction(hud.force_limit_n, hud.force_max_n), 0.9f);
  EXPECT_EQ(gauge_fraction(-1.0f, 4.0f), 0.0f);
  EXPECT_EQ(gauge_fraction(5.0f, 4.0f), 1.0f);
  EXPECT_EQ(gauge_fraction(1.0f, 0.0f), 0.0f);
}

}  // namespace
}  // namespace hysim::render
