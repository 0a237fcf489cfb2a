// The endoscope view: an OpenGL 3.3 core renderer of a MeshView seen through the hysteroscope,
// offscreen (hidden GLFW window + framebuffer object) or in a window, with instrument and the
// Dear ImGui head-up display (render/hud.hpp).
// All calls on the thread that created it (the GL context is current there). docs/render.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "render/camera.hpp"
#include "render/hud.hpp"
#include "render/image.hpp"
#include "render/mesh_view.hpp"

namespace hysim::render {

enum class InstrumentKind : std::uint8_t { none, grasper, loop };

//! The instrument in the working channel, fixed to the scope shaft below the optic (6 o'clock).
struct Instrument {
  InstrumentKind kind = InstrumentKind::none;
  float extension_m = 0.010f;     //!< [m] how far the instrument tip is ahead of the lens, [0, 40] mm
  float jaw_opening_deg = 25.0f;  //!< [deg] grasper jaw opening, [0, 60]
};

//! Blood in the distension fluid (a resection's bleeders): light along a path of length d through
//! it keeps exp(-extinction (fraction d + sum of plume fraction x chord through the plume)).
struct BloodInFluid {
  float fraction = 0.0f;            //!< blood volume fraction of the mixed cavity fluid [-]
  float extinction_per_m = 2.0e4f;  //!< optical depth per metre per unit fraction [1/m]
  int plume_count = 0;              //!< [0, 8]
  float plumes[8][4] = {};          //!< xyz centre [m], radius [m]
  float plume_fraction[8] = {};     //!< blood fraction in each plume, over the mixed fluid [-]
};

//! Scene look that is not per vertex.
struct Style {
  bool polyp_petechiae = false;          //!< hemorrhagic spots (petechiae) on polyps (paper section 2.2)
  float headlight_gain = 1.0f;           //!< light output relative to the default [-]
  float fluid_extinction_per_m = 18.0f;  //!< [1/m] attenuation of the distension fluid along the light path
  BloodInFluid blood;                    //!< blood in the fluid (set per frame)
};

enum class ViewMode : std::uint8_t { endoscope, outside };

//! Keys a window reports as held (the session's keyboard layout is the engine's, docs/session.md).
enum class Key : std::uint8_t { left, right, up, down, w, s, q, a, e, d, i, k, l, j, space, c, x, v, escape, enter };
inline constexpr std::size_t kKeyCount = static_cast<std::size_t>(Key::enter) + 1;

//! The mouse over a window, as of the last present().
struct MouseState {
  float x_px = 0.0f, y_px = 0.0f;    //!< [px] cursor in the output frame's pixels (y down)
  bool left = false, right = false;  //!< buttons held
  double scroll_notches = 0.0;       //!< vertical wheel notches since the window opened (+: away from the user)
  bool over_ui = false;              //!< the cursor is over a Dear ImGui window (the interface has the mouse)
};

struct RendererOptions {
  int width = 640;      //!< [px] output frame, [64, 4096]
  int height = 480;     //!< [px]
  bool window = false;  //!< true: visible GLFW window; false: offscreen (hidden window + FBO)
  std::string title = "hysim";
  float supersampling = 1.0f;  //!< scene-pass resolution relative to the lens's centre magnification, [0.5, 2]
  //! Window mode: a band this wide [px] on the window's left for a Dear ImGui interface (set_ui),
  //! the frame shown to its right; 0: no interface, [0, 2048].
  int ui_width = 0;
  //! Window mode without a band: the caller's Dear ImGui interface (set_ui) is drawn over the
  //! whole frame, in the same ImGui frame as the HUD (a start screen, a pause menu, a debrief).
  bool ui_over_frame = false;
  //! Window mode: Esc closes the window (the editor); false: Esc is only counted (key_presses), the
  //! caller decides (the session's pause menu).
  bool escape_closes = true;
};

class Renderer {
 public:
  //! A renderer with its own GL context; an error (never a crash) when no OpenGL 3.3 core context
  //! can be had (no display, GL too old) or the options are out of range.
  static Expected<std::unique_ptr<Renderer>> create(const RendererOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  //! Copies the mesh to the GPU (call once per frame with the current snapshot; the spans are not
  //! kept). Normals are recomputed (area-weighted) unless the view carries them.
  Status upload(const MeshView& mesh);

  //! Draws the last uploaded mesh in the current view mode into the output frame, then the HUD
  //! when it is visible and (ui_over_frame, in a window) the caller's interface, with Dear ImGui.
  Status draw(const EndoscopeCamera& camera, const Instrument& instrument, const Hud& hud);

  //! The output frame, top row first.
  Image read_pixels() const;

  Style& style();
  ViewMode view_mode() const;
  void set_view_mode(ViewMode mode);

  //! Window mode: shows the frame, handles keys (O toggles the outside view, Esc closes unless
  //! escape_closes is false). Offscreen: no-op.
  void present();
  //! False once the user closed the window; always true offscreen.
  bool window_open() const;
  //! Window mode: whether `key` is held, as of the last present() (which polls events). Offscreen: false.
  bool key_down(Key key) const;
  //! Window mode: how many times `key` went down since the window opened (every press counts, however
  //! short, as of the last present()). Offscreen: 0.
  std::uint32_t key_presses(Key key) const;
  //! Window mode: the mouse as of the last present(). Offscreen: all zero.
  MouseState mouse() const;
  //! The content scale the interface is drawn at: the monitor's scale (GLFW) over the framebuffer's
  //! own scale (which the backend already applies), in [1, 4]; 1 offscreen.
  float content_scale() const;
  //! Window mode: asks the window to close (window_open() turns false after the next present()).
  void close();
  //! Window mode: the window's title. Offscreen: no-op.
  void set_title(const std::string& title);
  //! Window mode with a ui_width band: `frame` runs once per present(), after the frame is shown and
  //! between Dear ImGui's NewFrame and Render, so it may call any ImGui widget (the GLFW and OpenGL3
  //! backends are render's: the caller never touches GLFW or GL). With ui_over_frame: once per
  //! draw(), over the frame, after the HUD. While a widget has the keyboard (a text field), the
  //! keys are the widget's. Offscreen, or a window with neither: never called.
  void set_ui(std::function<void()> frame);

  int width() const;
  int height() const;
  //! GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) Mesa 22.3.6".
  std::string gl_description() const;

 private:
  struct Impl;
  explicit Renderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace hysim::render
