// What the window shows of a session snapshot: a resection's HUD lines name the instrument, say
// CUT only while the pedal energises the loop electrode, give the grasper's jaws, the extension in
// mm, the removed fraction in % and the chips left; a perforation gives a red alert from then on;
// a snapshot of another task has neither, and no instrument is drawn for it.
#include "engine/session_view.hpp"

#include <gtest/gtest.h>

namespace hysim::engine {
namespace {

Snapshot resection_snapshot() {
  Snapshot s;
  s.resect = true;
  s.time_s = 75.0;
  s.instrument = Instrument::loop_electrode;
  s.pedal = true;
  s.extension_m = 0.0123;
  s.removed_fraction = 0.345;
  s.chips_left = 3;
  return s;
}

TEST(SessionView, ResectionHudNamesInstrumentPedalExtensionRemovedAndChips) {
  Snapshot s = resection_snapshot();
  const auto lines = resection_status(s);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "LOOP ELECTRODE  CUT");
  EXPECT_EQ(lines[1], "EXT 12.3 mm  REMOVED 34.5 %  CHIPS 3");
  s.pedal = false;
  EXPECT_EQ(resection_status(s)[0], "LOOP ELECTRODE  pedal up");
  // The cold loop carries no current: the pedal never reads CUT.
  s.instrument = Instrument::cold_loop;
  s.pedal = true;
  EXPECT_EQ(resection_status(s)[0], "COLD LOOP  pedal down, no current");
  s.instrument = Instrument::grasper;
  s.grasp = true;
  EXPECT_EQ(resection_status(s)[0], "GRASPER  jaws CLOSED");
  s.grasp = false;
  EXPECT_EQ(resection_status(s)[0], "GRASPER  jaws open");
  for (const Instrument i : {Instrument::loop_electrode, Instrument::cold_loop, Instrument::grasper}) {
    s.instrument = i;
    for (const bool pedal : {false, true}) {
      s.pedal = pedal;
      EXPECT_EQ(resection_status(s)[0].find("CUT") != std::string::npos, pedal && i == Instrument::loop_electrode);
    }
  }
}

TEST(SessionView, APerforationIsARedAlertFromThenOn) {
  Snapshot s = resection_snapshot();
  EXPECT_TRUE(resection_alert(s).empty());
  EXPECT_TRUE(overlay_of(s, "b").alert.empty());
  s.perforation_t_s = 65.4;
  EXPECT_EQ(resection_alert(s), "PERFORATION at 01:05: the cut reached the serosa");
  const render::Overlay o = overlay_of(s, "brief");
  EXPECT_EQ(o.alert, resection_alert(s));
  EXPECT_EQ(o.status, resection_status(s));
  EXPECT_EQ(o.briefing, "brief");
}

TEST(SessionView, OtherTasksHaveNoResectionHudAndNoInstrumentDrawn) {
  Snapshot s;
  s.perforation_t_s = 3.0;  // not a resection: ignored
  EXPECT_TRUE(resection_status(s).empty());
  EXPECT_TRUE(resection_alert(s).empty());
  EXPECT_EQ(instrument_of(s).kind, render::InstrumentKind::none);
  // A resection draws its instrument at its extension, the grasper's jaws shut when closed.
  s = resection_snapshot();
  EXPECT_EQ(instrument_of(s).kind, render::InstrumentKind::loop);
  EXPECT_FLOAT_EQ(instrument_of(s).extension_m, 0.0123f);
  s.instrument = Instrument::grasper;
  s.grasp = true;
  EXPECT_EQ(instrument_of(s).kind, render::InstrumentKind::grasper);
  EXPECT_EQ(instrument_of(s).jaw_opening_deg, 0.0f);
}

}  // namespace
}  // namespace hysim::engine
