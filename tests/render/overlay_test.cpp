// The head-up display's layout, without GL: long briefings wrap inside the frame, and the status
// lines and the alert of a resection sit above the force gauge clear of every other part from
// 640 x 480 up; wrapping keeps every word and honours the width.
#include "render/overlay.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>

namespace hysim::render {
namespace {

// The library's longest resection briefing (scenarios/cases/resect-polyp-sessile.toml) and the
// widest status lines the engine writes (engine/session_view.cpp).
Overlay resection_overlay() {
  Overlay o;
  o.visible = true;
  o.elapsed_s = 899.0f;
  o.force_n = 3.3f;
  o.pressure_pa = 19999.0f;
  o.briefing =
      "A 52-year-old patient with postmenopausal bleeding. Resect the polyp down to its base with\n"
      "the loop, keep off the myometrium, and take out the chips.\n";
  o.status = {"COLD LOOP  pedal down, no current", "EXT 30.0 mm  REMOVED 100.0 %  CHIPS 512",
              "mannitol-5  DEFICIT 2499 mL  (warn 1875, stop 2500)"};
  o.alert = "PERFORATION at 14:59: the cut reached the serosa";
  return o;
}

bool overlap(const Rect& a, const Rect& b) {
  return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}

TEST(Overlay, ResectionLinesAndAWrappedBriefingFitWithoutOverlapFrom640x480Up) {
  for (const auto& [w, h] : {std::pair{640, 480}, {800, 600}, {1024, 768}, {1280, 1024}, {1920, 1080}}) {
    const auto boxes = overlay_boxes(resection_overlay(), w, h);
    int status = 0, alert = 0;
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const Rect& a = boxes[i].rect;
      EXPECT_GE(a.x, 0.0f) << w << "x" << h << " box " << i;
      EXPECT_GE(a.y, 0.0f) << w << "x" << h << " box " << i;
      EXPECT_LE(a.x + a.w, static_cast<float>(w)) << w << "x" << h << " box " << i;
      EXPECT_LE(a.y + a.h, static_cast<float>(h)) << w << "x" << h << " box " << i;
      status += boxes[i].part == OverlayBox::Part::status;
      alert += boxes[i].part == OverlayBox::Part::alert;
      for (std::size_t j = i + 1; j < boxes.size(); ++j)
        EXPECT_FALSE(overlap(a, boxes[j].rect)) << w << "x" << h << ": boxes " << i << " and " << j;
    }
    // Each status line and the alert on one line of their own (no wrapping at these sizes).
    EXPECT_EQ(status, 3) << w << "x" << h;
    EXPECT_EQ(alert, 1) << w << "x" << h;
  }
}

TEST(Overlay, NoStatusOrAlertDrawsNoneOfTheirBoxes) {
  Overlay o = resection_overlay();
  o.status.clear();
  o.alert.clear();
  for (const auto& b : overlay_boxes(o, 640, 480))
    EXPECT_TRUE(b.part != OverlayBox::Part::status && b.part != OverlayBox::Part::alert);
  o.visible = false;
  EXPECT_TRUE(overlay_boxes(o, 640, 480).empty());
  EXPECT_TRUE(build_overlay(o, 640, 480).empty());
}

TEST(Overlay, WrappingKeepsEveryWordAndHonoursTheWidth) {
  const std::string text = "Resect the polyp down to its base with the loop, keep off the myometrium\nand go";
  for (const float width : {150.0f, 400.0f, 5000.0f}) {
    const auto lines = wrap_lines(text, width, 2.0f);
    std::string words;
    for (const auto& l : lines) {
      EXPECT_LE(text_width(l, 2.0f), width) << "'" << l << "'";
      words += (words.empty() ? "" : " ") + l;
    }
    std::string expected = text;
    std::replace(expected.begin(), expected.end(), '\n', ' ');
    EXPECT_EQ(words, expected) << width;
  }
  EXPECT_EQ(wrap_lines(text, 5000.0f, 1.0f).size(), 2u);  // lines that fit keep their breaks
  // What a wrapped line leaves over carries on into the next line, not onto a line of its own,
  // unless an empty line ends the paragraph.
  const float two_words = text_width("aaa bbb", 1.0f);
  EXPECT_EQ(wrap_lines("aaa bbb ccc\nddd", two_words, 1.0f), (std::vector<std::string>{"aaa bbb", "ccc ddd"}));
  EXPECT_EQ(wrap_lines("aaa bbb ccc\n\nddd", two_words, 1.0f), (std::vector<std::string>{"aaa bbb", "ccc", "", "ddd"}));
  // A word too wide on its own is cut where it stops fitting; nothing is lost.
  const auto cut = wrap_lines("PERFORATION", 20.0f, 1.0f);
  ASSERT_GT(cut.size(), 1u);
  std::string joined;
  for (const auto& l : cut) joined += l;
  EXPECT_EQ(joined, "PERFORATION");
}

}  // namespace
}  // namespace hysim::render
