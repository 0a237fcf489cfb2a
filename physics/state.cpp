#include "physics/state.hpp"

namespace hysim::physics {

void State::set_position(std::size_t i, const Vec3& p) {
  for (int c = 0; c < 3; ++c) x[4 * i + static_cast<std::size_t>(c)] = static_cast<float>(p[c]);
  forces_valid = false;
  bvh_fresh = false;  // a node moved outside step(), perhaps a fixed one: refit, re-pair
  wake();
}

void State::set_velocity(std::size_t i, const Vec3& u) {
  for (int c = 0; c < 3; ++c) v[4 * i + static_cast<std::size_t>(c)] = static_cast<float>(u[c]);
  forces_valid = false;
  wake();
}

State make_state(const Model& model) {
  State s;
  const std::size_t n = model.node_count();
  s.x.assign(4 * n, 0.0f);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < 3; ++c) s.x[4 * i + c] = static_cast<float>(model.rest_position_m[3 * i + c]);
  s.v.assign(4 * n, 0.0f);
  s.f.assign(4 * n, 0.0f);
  s.good_x = s.x;
  s.good_v = s.v;
  s.bvh_boxes.assign(model.bvh.size(), Box{});
  s.bvh_ref_x = s.x;
  s.pair_ref_x = s.x;
  s.slice_epoch.fill(~std::uint64_t{0});
  s.node_weight.assign(n, 0.0f);
  s.pair_contacts.resize(kMaxPathologyPairs);
  s.triangle_stamp.assign(model.triangle_count(), 0u);
  return s;
}

}  // namespace hysim::physics
