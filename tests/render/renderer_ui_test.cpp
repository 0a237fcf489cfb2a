// The renderer's Dear ImGui band (the editor's window, docs/editor.md): the caller's widgets run
// once per present() in a window with a band, never offscreen; a band out of range is bad input.
// Needs a display (xvfb-run).
#include <gtest/gtest.h>
#include <imgui.h>
#include <unistd.h>

#include <string>

#include "render/renderer.hpp"

namespace hysim::render {
namespace {

TEST(RendererUi, TheCallersWidgetsRunOncePerPresentInAWindowWithABand) {
  RendererOptions options;
  options.width = 200;
  options.height = 160;
  options.window = true;
  options.ui_width = 160;
  options.title = "hysim ui test " + std::to_string(::getpid());
  auto window = Renderer::create(options);
  ASSERT_TRUE(window) << window.error().message;
  Renderer& w = *window.value();
  int frames = 0;
  float display_width = 0.0f;
  w.set_ui([&] {
    ++frames;
    display_width = ImGui::GetIO().DisplaySize.x;
    ImGui::Begin("test");
    ImGui::Text("frame %d", frames);
    ImGui::End();
  });
  w.present();
  w.present();
  EXPECT_EQ(frames, 2);
  EXPECT_EQ(display_width, 360.0f) << "the window is the band plus the frame";
  EXPECT_EQ(w.width(), 200) << "the frame keeps its size";

  // Offscreen, the band is ignored and no widget runs.
  options.window = false;
  auto offscreen = Renderer::create(options);
  ASSERT_TRUE(offscreen) << offscreen.error().message;
  int offscreen_frames = 0;
  offscreen.value()->set_ui([&] { ++offscreen_frames; });
  offscreen.value()->present();
  EXPECT_EQ(offscreen_frames, 0);

  options.ui_width = 5000;
  const auto bad = Renderer::create(options);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().kind, ErrorKind::bad_input);
  EXPECT_NE(bad.error().message.find("5000"), std::string::npos) << bad.error().message;
}

// Over the frame (the session window): the caller's widgets run once per draw(), in the frame the
// renderer reads back, drawn over the view; present() runs nothing more; the mouse and the content
// scale are the window's.
TEST(RendererUi, OverTheFrameTheWidgetsRunOncePerDrawInTheFrameItself) {
  RendererOptions options;
  options.width = 240;
  options.height = 180;
  options.window = true;
  options.ui_over_frame = true;
  options.escape_closes = false;
  options.title = "hysim ui over frame test " + std::to_string(::getpid());
  auto window = Renderer::create(options);
  ASSERT_TRUE(window) << window.error().message;
  Renderer& w = *window.value();
  int frames = 0;
  w.set_ui([&] {
    ++frames;
    ImGui::GetBackgroundDrawList()->AddRectFilled(ImVec2(20, 30), ImVec2(60, 70), IM_COL32(255, 0, 255, 255));
  });
  ASSERT_TRUE(w.draw(EndoscopeCamera{}, Instrument{}, Hud{}));
  w.present();
  w.present();
  EXPECT_EQ(frames, 1) << "once per draw, not per present";
  const Image image = w.read_pixels();
  const std::uint8_t* inside = image.at(40, 50);
  EXPECT_TRUE(inside[0] == 255 && inside[1] == 0 && inside[2] == 255) << "drawn into the frame read back";
  EXPECT_EQ(image.at(100, 100)[1], 0) << "the empty view stays black";
  EXPECT_GE(w.content_scale(), 1.0f);
  const MouseState m = w.mouse();
  EXPECT_EQ(m.scroll_notches, 0.0);
  EXPECT_TRUE(w.window_open());
  w.close();
  w.present();
  EXPECT_FALSE(w.window_open());
}

}  // namespace
}  // namespace hysim::render
