// Dear ImGui in a renderer's window (render-internal): Debian's libimgui-dev core with its GLFW and
// OpenGL3 backends, which Debian ships only as example sources (compiled into this library by
// render/CMakeLists.txt). One interface per process: the editor's window.
#pragma once

struct GLFWwindow;

namespace hysim::render::imgui_layer {

//! Creates the ImGui context and both backends for `window` (its GL context current); false if
//! a backend refuses (the error is then ImGui's assertion text on stderr).
bool init(GLFWwindow* window);
//! Starts a frame (after the renderer's blit, before the caller's widgets).
void begin_frame();
//! Renders the frame's widgets into the window's default framebuffer.
void end_frame();
//! Whether a widget has the keyboard (a text field being edited): the renderer's keys stay quiet.
bool wants_keyboard();
//! Destroys the backends and the context (the window's GL context current).
void shutdown();

}  // namespace hysim::render::imgui_layer
