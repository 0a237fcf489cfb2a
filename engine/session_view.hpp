// What the renderer is given of a running session: the scene mesh with the snapshot's positions and
// a resection's chips, the camera at the scope's pose, the instrument, and the head-up display
// (the screenshot and the window use them). Everything from a Snapshot (and the session's levels).
#pragma once

#include <string>
#include <vector>

#include "engine/render_scene.hpp"
#include "engine/simulation.hpp"
#include "render/camera.hpp"
#include "render/mesh_view.hpp"
#include "render/renderer.hpp"

namespace hysim::engine {

//! The renderer's view of a snapshot: the scene's topology, labels and ostia, the snapshot's
//! positions and chips (the view borrows this object's chip array until the next view()).
struct SessionMeshView {
  RenderScene base;
  std::vector<render::Blob> blobs;
  explicit SessionMeshView(const SessionScene& scene);
  render::MeshView view(const Snapshot& s);
};

//! The endoscope camera at `pose`, the lens "up" given before the oblique tilt the renderer applies.
render::EndoscopeCamera camera_of(const ScopePose& pose, double oblique_deg);

//! The instrument drawn for a snapshot: a resection's loop or grasper at its extension; in any
//! other session the grasper at the extension the E/D keys (or the device) give, its jaws closed
//! as far as the gripper is (Space held: shut).
render::Instrument instrument_of(const Snapshot& s);

//! The HUD's status lines: the instrument and its control (a resection: CUT only when the loop
//! electrode is energised; the grasper's jaws), the extension [mm] (a resection: removed fraction
//! [%] and chips left), the fluid deficit against its levels (caution past the warning, danger past
//! the stop) and (a resection) the bleeding.
std::vector<render::HudLine> status_lines(const Snapshot& s);
//! The HUD's alert for any session, the gravest first: the procedure stopped for the fluid, a
//! perforation ("PERFORATION at mm:ss"), the tip held into the wall half the way to a perforation's
//! depth, the deficit past its warning, bleeding that clouds the view; empty when none.
std::string alert_line(const Snapshot& s);
//! A session time as the HUD and the debrief show it: "mm:ss" (negative: 00:00).
std::string mm_ss(double t_s);

//! What the HUD needs beyond a snapshot: the briefing and the session's force and pressure levels.
struct HudContext {
  std::string briefing;
  double force_risk_n = 2.5;                 //!< [N] the perforation-risk threshold (MetricsConfig)
  double force_limit_n = 3.3;                //!< [N] the device's force limit (HapticParams)
  double mean_arterial_pressure_pa = 13332;  //!< [Pa] the pressure gauge turns amber above it
};
//! The HUD context of a loaded simulation.
HudContext hud_context(const Simulation& sim, const std::string& briefing);

//! The trainee's HUD for a snapshot: time, force, pressure, the briefing, the status lines, the
//! alert, and the perforation's red tint.
render::Hud hud_of(const Snapshot& s, const HudContext& context);
//! The blood in the fluid the view draws (a resection's bleeders; none otherwise).
render::BloodInFluid blood_of(const Snapshot& s);

}  // namespace hysim::engine
