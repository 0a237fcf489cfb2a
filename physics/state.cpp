#include "physics/state.hpp"

namespace hysim::physics {

void State::set_position(std::size_t i, const Vec3& p) {
  for (int c = 0; c < 3; ++c) x[4 * i + static_cast<std::size_t>(c)] = static_cast<float>(p[c]);
  work.forces_valid = false;
  work.bvh_fresh = false;  // a node moved outside step(), perhaps a fixed one: refit, re-pair
  wake();
}

void State::set_velocity(std::size_t i, const Vec3& u) {
  for (int c = 0; c < 3; ++c) v[4 * i + static_cast<std::size_t>(c)] = static_cast<float>(u[c]);
  work.forces_valid = false;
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
  StepWork& w = s.work;
  w.good_x = s.x;
  w.good_v = s.v;
  w.bvh_boxes.assign(model.bvh.size(), Box{});
  w.bvh_ref_x = s.x;
  w.pair_ref_x = s.x;
  w.slice_epoch.fill(~std::uint64_t{0});
  ContactScratch& c = s.scratch;
  c.query.assign(kMaxToolContacts, 0u);
  c.candidates.assign(kMaxToolContacts, 0u);
  c.triangle_stamp.assign(model.triangle_count(), 0u);
  c.centre_m.assign(kMaxToolContacts, Vec3::Zero());
  c.normal.assign(kMaxToolContacts, Vec3::Zero());
  c.reach_m.assign(kMaxToolContacts, 0.0);
  c.fluid_mask.assign(kMaxToolContacts, 0u);
  c.node_weight.assign(n, 0.0f);
  c.pair_contacts.resize(kMaxPathologyPairs);
  c.fused_stamp.assign(model.triangle_count(), 0u);
  c.old_pairs.resize(kPairsPerSlice);
  c.fused_subtree_stamp.assign(model.bvh.size(), 0u);
  return s;
}

}  // namespace hysim::physics
