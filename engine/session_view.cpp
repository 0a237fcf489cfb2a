#include "engine/session_view.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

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

render::MeshView SessionMeshView::view(const Snapshot& s) {
  render::MeshView v = base.view();
  v.positions_m = s.positions_m;
  blobs.clear();
  for (std::uint32_t i = 0; i < s.chip_count && i < s.chips.size() && blobs.size() < render::kMaxBlobs; ++i) {
    const SnapshotChip& c = s.chips[i];
    if (!(c.radius_m > 0.0f)) continue;
    render::Blob b;
    std::copy(c.centre_m, c.centre_m + 3, b.centre_m);
    b.radius_m = std::min(c.radius_m, 0.019f);  // within what the renderer draws (a large free piece)
    b.tissue = c.myoma ? render::Tissue::myoma : render::Tissue::polyp;
    blobs.push_back(b);
  }
  v.blobs = blobs;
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

render::Instrument instrument_of(const Snapshot& s) {
  render::Instrument i;
  i.kind =
      s.resect && s.instrument != Instrument::grasper ? render::InstrumentKind::loop : render::InstrumentKind::grasper;
  i.extension_m = static_cast<float>(std::clamp(s.extension_m, 0.0, 0.040));
  // The jaws: a resection's grasper shut or open; otherwise as far as the gripper closes them.
  const double closed = s.resect ? (s.grasp ? 1.0 : 0.0) : std::clamp(s.gripper, 0.0, 1.0);
  i.jaw_opening_deg = static_cast<float>(25.0 * (1.0 - closed));
  return i;
}

namespace {

std::string upper(std::string text) {
  for (char& ch : text) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return text;
}

}  // namespace

std::string mm_ss(double t_s) {
  const int t = static_cast<int>(std::max(0.0, t_s));
  char text[16];
  std::snprintf(text, sizeof text, "%02d:%02d", t / 60, t % 60);
  return text;
}

std::vector<render::HudLine> status_lines(const Snapshot& s) {
  using render::Tone;
  std::vector<render::HudLine> lines;
  char text[128];
  if (s.resect) {
    std::string control;
    Tone tone = Tone::normal;
    switch (s.instrument) {
      case Instrument::loop_electrode:
        control = s.pedal ? "CUT" : s.coag ? "COAG" : "pedal up";
        if (s.pedal || s.coag) tone = Tone::caution;
        break;
      case Instrument::cold_loop:
        control = s.pedal ? "pedal down, no current" : "pedal up";
        break;
      case Instrument::grasper:
        control = s.grasp ? "jaws CLOSED" : "jaws open";
        break;
    }
    lines.push_back({upper(to_string(s.instrument)) + "  " + control, tone});
    std::snprintf(text, sizeof text, "EXT %.1f mm  REMOVED %.1f %%  CHIPS %u", 1000.0 * s.extension_m,
                  100.0 * s.removed_fraction, static_cast<unsigned>(s.chips_left));
    lines.push_back({text, Tone::normal});
  } else {
    std::snprintf(text, sizeof text, "GRASPER  %s  EXT %.1f mm", s.gripper >= 0.5 ? "jaws CLOSED" : "jaws open",
                  1000.0 * s.extension_m);
    lines.push_back({text, Tone::normal});
  }
  std::snprintf(text, sizeof text, "%s  DEFICIT %.0f mL  (warn %.0f, stop %.0f)",
                std::string(scenarios::to_string(s.medium)).c_str(), s.deficit_ml, s.warning_ml, s.stop_ml);
  const Tone fluid = s.fluid_stopped || (s.stop_ml > 0.0 && s.deficit_ml >= s.stop_ml) ? Tone::danger
                     : s.warning_ml > 0.0 && s.deficit_ml >= s.warning_ml              ? Tone::caution
                                                                                       : Tone::normal;
  lines.push_back({text, fluid});
  if (s.resect) {
    std::snprintf(text, sizeof text, "BLEEDERS %u open, %u bleeding  VIEW %.0f %%", s.bleeders_open, s.bleeders_flowing,
                  100.0 * s.view_transmittance);
    lines.push_back({text, s.bleeders_flowing > 0 ? Tone::caution : Tone::normal});
  }
  return lines;
}

render::BloodInFluid blood_of(const Snapshot& s) {
  render::BloodInFluid b;
  b.fraction = static_cast<float>(s.blood_fraction);
  b.extinction_per_m = s.blood_extinction_per_m;
  b.plume_count = static_cast<int>(std::min<std::uint32_t>(s.plume_count, 8));
  for (int i = 0; i < b.plume_count; ++i) {
    const SnapshotPlume& p = s.plumes[static_cast<std::size_t>(i)];
    for (int k = 0; k < 3; ++k) b.plumes[i][k] = p.centre_m[k];
    b.plumes[i][3] = p.radius_m;
    b.plume_fraction[i] = p.fraction;
  }
  return b;
}

std::string alert_line(const Snapshot& s) {
  // The gravest first: the procedure stopped for the fluid, a perforation, the deficit's warning.
  char line[112];
  if (s.fluid_stopped) {
    std::snprintf(line, sizeof line, "FLUID OVERLOAD: deficit %.0f mL, stop level %.0f mL", s.deficit_ml, s.stop_ml);
    return line;
  }
  if (s.perforation_t_s >= 0.0)
    return "PERFORATION at " + mm_ss(s.perforation_t_s) +
           (s.perforation_by_scope ? ": the scope went through the uterine wall" : ": the cut reached the serosa");
  // The scope held into the wall: half the way to a perforation's depth is a warning.
  if (s.wall_penetration_m >= 0.5 * kPerforationDepthM) {
    std::snprintf(line, sizeof line, "WALL: the tip presses %.1f mm into the wall (perforation at %.0f mm): ease off",
                  1000.0 * s.wall_penetration_m, 1000.0 * kPerforationDepthM);
    return line;
  }
  if (s.deficit_ml >= s.warning_ml && s.warning_ml > 0.0) {
    std::snprintf(line, sizeof line, "FLUID DEFICIT %.0f mL: past warning %.0f mL", s.deficit_ml, s.warning_ml);
    return line;
  }
  if (s.resect && s.view_transmittance < 0.5 && s.bleeders_flowing > 0)
    return "BLEEDING clouds the view: raise the pressure, or coagulate (V)";
  return {};
}

HudContext hud_context(const Simulation& sim, const std::string& briefing) {
  HudContext c;
  c.briefing = briefing;
  c.force_risk_n = sim.options().metrics.perforation_force_n;
  c.force_limit_n = sim.options().haptic.max_force_n;
  c.mean_arterial_pressure_pa = sim.distension().config().mean_arterial_pressure_pa;
  return c;
}

render::Hud hud_of(const Snapshot& s, const HudContext& context) {
  render::Hud h;
  h.visible = true;
  h.elapsed_s = static_cast<float>(s.time_s);
  h.force_n = static_cast<float>(s.force_n);
  h.force_risk_n = static_cast<float>(context.force_risk_n);
  h.force_limit_n = static_cast<float>(context.force_limit_n);
  h.force_max_n = std::max(4.0f, 1.2f * h.force_limit_n);
  h.pressure_pa = static_cast<float>(s.pressure_pa);
  if (context.mean_arterial_pressure_pa > 0.0)
    h.pressure_warn_pa = static_cast<float>(context.mean_arterial_pressure_pa);
  h.briefing = context.briefing;
  h.status = status_lines(s);
  h.alert = alert_line(s);
  h.perforated = s.perforation_t_s >= 0.0;
  return h;
}

}  // namespace hysim::engine
