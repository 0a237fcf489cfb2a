// The mouse as the scope's controls: a drag tilts at a rate set by its offset from the press point
// (a joystick: dead zone, full rate, the arrows' directions), a drag that starts over a menu and
// the wheel over a menu move nothing, a paused mouse counts nothing; and the same hand motion
// gives the same simulated motion at 3 and at 300 frames per second (the drag's rate and the
// wheel's queued insertion act per tick).
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "engine/input.hpp"
#include "engine/session_input.hpp"

namespace hysim::engine {
namespace {

render::MouseState at(float x, float y, bool left, double scroll = 0.0, bool over_ui = false) {
  render::MouseState m;
  m.x_px = x;
  m.y_px = y;
  m.left = left;
  m.scroll_notches = scroll;
  m.over_ui = over_ui;
  return m;
}

TEST(Mouse, ADragIsAJoystickFromThePressPoint) {
  MouseControls c;
  c.update(at(100, 100, true), 1.0f);
  EXPECT_EQ(c.drag_rate()[0], 0.0);
  c.update(at(100 + kDragDeadZonePx - 1, 100, true), 1.0f);
  EXPECT_EQ(c.drag_rate()[0], 0.0) << "inside the dead zone";
  c.update(at(100 + kDragDeadZonePx + 0.5 * kDragFullRatePx, 100, true), 1.0f);
  EXPECT_DOUBLE_EQ(c.drag_rate()[0], -0.5) << "right of the press: as the Right arrow (-1 at full rate)";
  c.update(at(100, 100 - 1000, true), 1.0f);
  EXPECT_DOUBLE_EQ(c.drag_rate()[1], 1.0) << "up: as the Up arrow, clamped at full rate";
  EXPECT_EQ(c.drag_rate()[0], 0.0);
  c.update(at(100, 100 - 1000, false), 1.0f);
  EXPECT_EQ(c.drag_rate()[1], 0.0) << "released: no rate";
  // At content scale 2 the same rate takes twice the pixels.
  c.update(at(0, 0, true), 2.0f);
  c.update(at(static_cast<float>(2 * (kDragDeadZonePx + 0.5 * kDragFullRatePx)), 0, true), 2.0f);
  EXPECT_DOUBLE_EQ(c.drag_rate()[0], -0.5);
}

TEST(Mouse, OverAMenuOrPausedTheMouseMovesNothing) {
  MouseControls c;
  c.update(at(10, 10, true, 0.0, true), 1.0f);  // pressed over a menu
  c.update(at(400, 10, true, 0.0, false), 1.0f);
  EXPECT_EQ(c.drag_rate()[0], 0.0) << "a drag that started over a menu is the menu's";
  c.update(at(400, 10, false, 3.0, true), 1.0f);
  EXPECT_EQ(c.wheel_notches(), 0.0) << "the wheel over a menu scrolls the menu";
  c.update(at(400, 10, false, 5.0, false), 1.0f);
  EXPECT_EQ(c.wheel_notches(), 2.0) << "over the view it counts";
  c.update(at(400, 10, true, 9.0, false), 1.0f, false);  // paused
  c.update(at(400, 10, false, 9.0, false), 1.0f);
  EXPECT_EQ(c.wheel_notches(), 2.0) << "nothing turned while paused counts later";
}

// One simulated second with the drag held at half rate and two wheel notches turned at the start,
// published at `fps`: the summed tilt and insertion rates (the motion the scope integrates).
std::array<double, 3> motion_at(int fps) {
  KeyboardInput k({.tick_s = 1e-3, .insertion_speed_m_per_s = 0.02});
  std::array<double, 3> sum{};
  const int ticks_per_frame = 1000 / fps;
  for (std::uint64_t tick = 0; tick < 1000; ++tick) {
    if (tick % static_cast<std::uint64_t>(ticks_per_frame) == 0) {
      KeyState s;
      s.drag_rate = {-0.5, 0.25};
      s.wheel_notches = 2.0;
      k.publish(s);
    }
    const TickInputs in = k.next(tick, static_cast<double>(tick) * 1e-3);
    for (int a = 0; a < 3; ++a) sum[a] += in.endoscope.translation_rate[a];
  }
  return sum;
}

TEST(Mouse, TheSameHandMotionGivesTheSameSimulatedMotionAt3And300Fps) {
  const auto slow = motion_at(3), fast = motion_at(300);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(slow[a], fast[a], 1e-9) << a;
  EXPECT_NEAR(slow[0], -500.0, 1e-9) << "half rate for 1000 ticks";
  // Two notches: 4 mm of insertion at 20 mm/s full rate, 200 ticks' worth of rate.
  EXPECT_NEAR(slow[2] * 1e-3 * 0.02, 2 * kWheelNotchM, 1e-12);
}

}  // namespace
}  // namespace hysim::engine
