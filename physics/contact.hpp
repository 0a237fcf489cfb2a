// Contact at run time: the instrument's god-object proxy with virtual coupling to the device, and
// pathology-vs-cavity penalty contact. Called by step(); public so that tests and fusion can use them.
#pragma once

#include <algorithm>

#include "physics/model.hpp"
#include "physics/state.hpp"

namespace hysim::physics {

//! Largest pathology penetration handled [m]; deeper vertex-triangle pairs are taken as not in contact.
inline constexpr double kPathologyMaxDepth = 3.0e-3;
//! Pathology vertex-triangle pairs are kept within this distance [m] (a vertex moving slower than
//! (reach - 4 kPairDrift) / (slices * tick) = 0.16 m/s at 1 ms cannot cross a triangle unpaired).
inline constexpr double kPathologyReach = 1.5e-3;
//! Wall faces paired with one pathology vertex at most: its nearest within the reach.
inline constexpr std::size_t kPairsPerNode = 4;
//! God-object sweeps per tick at most, and the push [m] below which a sweep counts as settled.
inline constexpr int kProxySweeps = 8;
inline constexpr double kProxyTolerance = 1.0e-6;
//! Contact skin [m] of a shape of radius r [m]: triangles within r + skin share the tool's force,
//! weighted (r + skin - distance) / skin. A skin as wide as the radius spreads the force like a contact
//! patch and keeps the weights smooth as the tissue moves (a thin skin lets the contact set flip
//! between ticks, a tick-rate limit cycle on fast, unscaled tissue).
inline double tool_skin(double radius_m) { return radius_m > 0.2e-3 ? radius_m : 0.2e-3; }

//! Coupling stiffness actually used [N/m]: min(requested, margin * 2 (b - B) / T, the model's planned K),
//! the passivity bound of Colgate & Schenkel (b > K T / 2 + B) for device damping b, virtual damping B.
double coupling_stiffness_limit(const HapticParams& haptic, double tick_s, double planned_n_per_m);

//! Refits the BVH boxes (grown by kBvhMargin) when a collision node has moved farther than the
//! margin since the last refit, or when the boxes were never fit; otherwise leaves them. In the same
//! pass, begins a new pathology pair epoch when a collision node has moved farther than kPairDrift.
void maintain_bvh(const Model& model, State& state);

//! Once per tick, after maintain_bvh: moves the proxy onto the surface (god-object) and picks the
//! contact triangles, in five phases: broad phase (candidate triangles near the tool's path), side
//! classification (which side of each candidate the tool belongs on), god-object sweeps (the
//! proxy), contact weighting (triangles within the skin share the force) and coupling (K limited by
//! passivity, the plan and the patch). Per-tick scratch lives in State::scratch. Every substep the
//! proxy then rides on its contact points and the coupling force K (proxy - device) + B (proxy
//! velocity - device velocity), clamped to max force, goes to the device and, negated, into the tissue.
void update_tool_contact(const Model& model, State& state, double tick_s);

//! Every tick, after maintain_bvh, one slice of the pathology vertices: their pairs with cavity triangles within
//! kPathologyReach (not fused neighbours at rest). A slice already paired in this pair epoch keeps its pairs.
void update_pathology_pairs(const Model& model, State& state);

//! Every substep: adds the tool's tissue force and the pathology penalty forces to state.f.
void accumulate_contact_forces(const Model& model, State& state);

}  // namespace hysim::physics
