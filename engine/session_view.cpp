#include "engine/session_view.hpp"

#include <cmath>

namespace hysim::engine {

SessionMeshView::SessionMeshView(const SessionScene& scene) : base(to_render_scene(scene.mesh)) {
  for (std::size_t t = 0; t < scene.targets.size() && t < 2; ++t) {  // targets 0, 1: the ostia
    const auto& p = scene.targets[t].position_m;
    render::Ostium o;
    o.centre_m[0] = static_cast<float>(p.x());
    o.centre_m[1] = static_cast<float>(p.y());
    o.centre_m[2] = static_cast<float>(p.z());
    o.radius_m = kOstiumRadiusM;
    base.ostia.push_back(o);
  }
}

render::MeshView SessionMeshView::view(const Snapshot& s) const {
  render::MeshView v = base.view();
  v.positions_m = s.positions_m;
  return v;
}

render::EndoscopeCamera camera_of(const ScopePose& pose, double oblique_deg) {
  // The renderer tilts by the oblique angle itself: hand it the lens "up" before the tilt.
  const double a = oblique_deg * M_PI / 180.0;
  const Vec3 up0 = std::cos(a) * pose.up + std::sin(a) * pose.view_dir;
  render::EndoscopeCamera c;
  c.tip_m = {static_cast<float>(pose.tip_m.x()), static_cast<float>(pose.tip_m.y()),
             static_cast<float>(pose.tip_m.z())};
  c.axis = {static_cast<float>(pose.shaft_dir.x()), static_cast<float>(pose.shaft_dir.y()),
            static_cast<float>(pose.shaft_dir.z())};
  c.up = {static_cast<float>(up0.x()), static_cast<float>(up0.y()), static_cast<float>(up0.z())};
  c.oblique_deg = static_cast<float>(oblique_deg);
  return c;
}

render::Overlay overlay_of(const Snapshot& s, const std::string& briefing) {
  render::Overlay o;
  o.visible = true;
  o.elapsed_s = static_cast<float>(s.time_s);
  o.force_n = static_cast<float>(s.force_n);
  o.pressure_pa = static_cast<float>(s.pressure_pa);
  o.briefing = briefing;
  return o;
}

}  // namespace hysim::engine
