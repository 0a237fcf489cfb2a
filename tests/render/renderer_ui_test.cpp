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

}  // namespace
}  // namespace hysim::render
