#include "render/imgui_layer.hpp"

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

namespace hysim::render {

std::unique_ptr<ImguiLayer> ImguiLayer::create(GLFWwindow* window, bool input, float scale) {
  IMGUI_CHECKVERSION();
  std::unique_ptr<ImguiLayer> layer(new ImguiLayer());
  ImGuiContext* previous = ImGui::GetCurrentContext();
  layer->context_ = ImGui::CreateContext();
  layer->input_ = input;
  ImGui::SetCurrentContext(layer->context_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no imgui.ini beside the user's files
  io.LogFilename = nullptr;
  ImGui::StyleColorsDark();
  // High-DPI: the built-in font and every size scaled by the content scale.
  ImGui::GetStyle().ScaleAllSizes(scale);
  io.FontGlobalScale = scale;
  // install_callbacks: ImGui's callbacks chain to the renderer's (installed before).
  layer->platform_ = input && ImGui_ImplGlfw_InitForOpenGL(window, true);
  layer->renderer_ = (!input || layer->platform_) && ImGui_ImplOpenGL3_Init("#version 330 core");
  if (!layer->renderer_) layer.reset();  // the destructor shuts down what was set up
  if (previous != nullptr) ImGui::SetCurrentContext(previous);
  return layer;
}

ImguiLayer::~ImguiLayer() {
  if (context_ == nullptr) return;
  ImGui::SetCurrentContext(context_);
  if (renderer_) ImGui_ImplOpenGL3_Shutdown();
  if (platform_) ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext(context_);
}

void ImguiLayer::make_current() const { ImGui::SetCurrentContext(context_); }

void ImguiLayer::begin_frame(int width_px, int height_px) {
  make_current();
  ImGui_ImplOpenGL3_NewFrame();
  if (platform_) ImGui_ImplGlfw_NewFrame();  // mouse, keys and time from the window
  ImGuiIO& io = ImGui::GetIO();
  if (!platform_) io.DeltaTime = 1.0f / 60.0f;  // offscreen: a fixed step (the same pixels every time)
  io.DisplaySize = ImVec2(static_cast<float>(width_px), static_cast<float>(height_px));
  io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
  ImGui::NewFrame();
}

void ImguiLayer::begin_window_frame() {
  make_current();
  ImGui_ImplOpenGL3_NewFrame();
  if (platform_) ImGui_ImplGlfw_NewFrame();
  ImGui::NewFrame();
}

void ImguiLayer::end_frame() {
  make_current();
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

bool ImguiLayer::wants_keyboard() const {
  make_current();
  return ImGui::GetIO().WantCaptureKeyboard;
}

bool ImguiLayer::wants_mouse() const {
  make_current();
  return ImGui::GetIO().WantCaptureMouse;
}

}  // namespace hysim::render
