#include "engine/edit_view.hpp"

#include "engine/scene_setup.hpp"
#include "engine/scope.hpp"
#include "engine/session_view.hpp"
#include "render/renderer.hpp"

namespace hysim::engine {

RenderScene edit_render_scene(const pathology::Scene& scene) {
  RenderScene out = to_render_scene(scene.mesh);
  for (const auto* landmark : {&scene.organ.left_ostium, &scene.organ.right_ostium}) {
    render::Ostium o;
    for (int i = 0; i < 3; ++i) o.centre_m[i] = static_cast<float>(landmark->position_m[i]);
    o.radius_m = kOstiumRadiusM;
    out.ostia.push_back(o);
  }
  return out;
}

render::EndoscopeCamera edit_start_camera(const pathology::Scene& scene, const scenarios::Session& session) {
  const ScopeConfig config = session_scope(scene.mesh, scene.organ, session);
  ScopeState state;
  state.insertion_m = config.start_insertion_m;
  clamp_state(config, state);
  return camera_of(scope_pose(config, state), config.oblique_deg);
}

std::optional<std::string> render_edit_png(const pathology::Scene& scene, const scenarios::Session& session,
                                           const std::string& png, int width, int height) {
  render::RendererOptions options;
  options.width = width;
  options.height = height;
  auto renderer = render::Renderer::create(options);
  if (!renderer) return renderer.error().message;
  render::Renderer& r = *renderer.value();
  const RenderScene view = edit_render_scene(scene);
  if (auto status = r.upload(view.view()); !status) return status.error().message;
  if (auto status = r.draw(edit_start_camera(scene, session), render::Instrument{}, render::Hud{}); !status)
    return status.error().message;
  if (auto status = render::save_png(r.read_pixels(), png); !status) return status.error().message;
  return std::nullopt;
}

}  // namespace hysim::engine
