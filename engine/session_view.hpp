// What the renderer is given of a running session: the scene mesh with the snapshot's positions and
// a resection's chips, the camera at the scope's pose, the instrument of a resection, and the
// head-up overlay (the screenshot and the window use them). Everything from a Snapshot only.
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

//! The instrument drawn for a snapshot: a resection's loop or grasper at its extension; none else.
render::Instrument instrument_of(const Snapshot& s);

//! A resection's HUD lines: the instrument and its control (the pedal: CUT only when the loop
//! electrode is energised; the grasper's jaws), then extension [mm], removed fraction [%] and chips
//! left. Empty for a snapshot of another task.
std::vector<std::string> resection_status(const Snapshot& s);
//! The red HUD message once a resection perforated the wall; empty before and in other tasks.
std::string resection_alert(const Snapshot& s);

//! The trainee's overlay for a snapshot: time, force, pressure, the briefing and (a resection) the
//! status lines and the perforation alert.
render::Overlay overlay_of(const Snapshot& s, const std::string& briefing);
//! The blood in the fluid the view draws (a resection's bleeders; none otherwise).
render::BloodInFluid blood_of(const Snapshot& s);

}  // namespace hysim::engine
