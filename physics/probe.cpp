#include "physics/probe.hpp"

#include "physics/step.hpp"

namespace hysim::physics {

std::vector<ProbePoint> probe_curve(const Model& model, const ProbeSpec& spec, std::span<const double> displacements) {
  State s = make_state(model);
  s.cavity_pressure_pa = spec.pressure_pa;
  s.haptic = spec.haptic;
  s.tool.active = true;
  s.tool.shape_count = 1;
  s.tool.shapes[0] = {.a_m = Vec3::Zero(), .b_m = Vec3::Zero(), .radius_m = spec.tool_radius_m};
  const Vec3 n = spec.outward.normalized();
  // Device (sphere centre) position for a displacement d past the surface.
  const auto device_at = [&](double d) { return Vec3(spec.surface_point_m + (spec.tool_radius_m - d) * n); };
  s.tool.device_position_m = device_at(-1.0e-3);
  for (int t = 0; t < 200; ++t) step(model, s);  // settle the pressure load, tool clear of the tissue
  std::vector<ProbePoint> curve;
  double current = -1.0e-3;
  for (const double d : displacements) {
    constexpr int ramp = 100;
    for (int t = 1; t <= ramp; ++t) {
      s.tool.device_position_m = device_at(current + (d - current) * t / ramp);
      s.tool.device_velocity_m_s = -n * (d - current) / (ramp * model.options.tick_s);
      step(model, s);
    }
    s.tool.device_velocity_m_s.setZero();
    for (int t = 0; t < spec.settle_ticks; ++t) step(model, s);
    current = d;
    const double proxy_depth = spec.tool_radius_m - (s.proxy_position_m - spec.surface_point_m).dot(n);
    curve.push_back({d, s.device_force_n.dot(n), proxy_depth});
  }
  return curve;
}

}  // namespace hysim::physics
