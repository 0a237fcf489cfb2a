// Dear ImGui for one renderer (render-internal): Debian's libimgui-dev core with its OpenGL3
// backend and, for a visible window, its GLFW backend (Debian ships both only as example sources,
// compiled into this library by render/CMakeLists.txt). Each renderer owns its own ImGui context,
// made current around every use, so a session's window and its offscreen screenshot renderer live
// side by side.
#pragma once

#include <memory>

struct GLFWwindow;
struct ImGuiContext;

namespace hysim::render {

class ImguiLayer {
 public:
  //! A context for `window` (its GL context current). input: the GLFW backend feeds it the window's
  //! mouse and keys (a visible window); else the caller gives the display size per frame
  //! (offscreen). scale: the content scale the fonts and sizes are scaled by. Null if a backend
  //! refuses (ImGui's reason is then on stderr).
  static std::unique_ptr<ImguiLayer> create(GLFWwindow* window, bool input, float scale);
  ~ImguiLayer();
  ImguiLayer(const ImguiLayer&) = delete;
  ImguiLayer& operator=(const ImguiLayer&) = delete;

  //! Makes this layer's context ImGui's current one (before any ImGui call or GLFW event poll).
  void make_current() const;
  //! Starts a frame of width x height px drawn 1:1 into the framebuffer bound at end_frame (the
  //! mouse, with input, in the window's coordinates).
  void begin_frame(int width_px, int height_px);
  //! Starts a frame over the whole window's framebuffer (the GLFW backend's size and scale).
  void begin_window_frame();
  //! Renders the frame's widgets into the bound framebuffer.
  void end_frame();
  //! Whether a widget has the keyboard (a text field being edited) or the mouse (over a window).
  bool wants_keyboard() const;
  bool wants_mouse() const;

 private:
  ImguiLayer() = default;
  ImGuiContext* context_ = nullptr;
  bool input_ = false;
  bool platform_ = false, renderer_ = false;  // which backends are initialised
};

}  // namespace hysim::render
