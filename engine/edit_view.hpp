// What the editor draws of a built scene (`hysim edit`): the fused mesh with the organ's ostia for
// the renderer, and the endoscope at a session's start (tip just past the internal os, the 30
// degree lens looking up the cavity), for the screenshot and the window alike.
#pragma once

#include <string>

#include "engine/render_scene.hpp"
#include "pathology/scene.hpp"
#include "render/camera.hpp"
#include "scenarios/resolve.hpp"

namespace hysim::engine {

//! The scene's mesh and its two tubal ostia.
RenderScene edit_render_scene(const pathology::Scene& scene);

//! The endoscope camera where a session of this case starts.
render::EndoscopeCamera edit_start_camera(const pathology::Scene& scene, const scenarios::Session& session);

//! Renders the endoscope view offscreen to `png` (staged there; the caller publishes it); the
//! error (no GL context, a write failure) says why.
std::optional<std::string> render_edit_png(const pathology::Scene& scene, const scenarios::Session& session,
                                           const std::string& png, int width, int height);

}  // namespace hysim::engine
