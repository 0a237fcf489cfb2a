// What the renderer is given of a running session: the scene mesh with the snapshot's positions,
// the camera at the scope's pose, and the head-up overlay (the screenshot and the window use them).
#pragma once

#include <string>

#include "engine/render_scene.hpp"
#include "engine/simulation.hpp"
#include "render/camera.hpp"
#include "render/mesh_view.hpp"
#include "render/renderer.hpp"

namespace hysim::engine {

//! The renderer's view of a snapshot: the scene's topology, labels and ostia, the snapshot's positions.
struct SessionMeshView {
  RenderScene base;
  explicit SessionMeshView(const SessionScene& scene);
  render::MeshView view(const Snapshot& s) const;
};

//! The endoscope camera at `pose`, the lens "up" given before the oblique tilt the renderer applies.
render::EndoscopeCamera camera_of(const ScopePose& pose, double oblique_deg);

//! The trainee's overlay for a snapshot: time, force, pressure and the briefing.
render::Overlay overlay_of(const Snapshot& s, const std::string& briefing);

}  // namespace hysim::engine
