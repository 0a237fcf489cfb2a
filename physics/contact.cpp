#include "physics/contact.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "physics/geometry.hpp"

namespace hysim::physics {

namespace {

Vec3 node(const State& s, std::uint32_t i) { return s.position(i); }

// A bound compared with a closest-point distance is trusted only beyond this relative margin (both
// are rounded), so the bound never drops a triangle the exact test would keep.
constexpr double kBoundSlack = 1.0 + 1e-9;

Vec3 unit_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double len = n.norm();
  return len > 0.0 ? Vec3(n / len) : Vec3::Zero();
}

void grow(Box& box, const Vec3& p, double r) {
  for (int c = 0; c < 3; ++c) {
    box.lo[c] = std::min(box.lo[c], static_cast<float>(p[c] - r));
    box.hi[c] = std::max(box.hi[c], static_cast<float>(p[c] + r));
  }
}

// Copies the (x, y, z) row of node v, or of each of `nodes`, from x into ref (the positions a later drift
// is measured from).
void remember_row(std::uint32_t v, const float* x, std::vector<float>& ref) {
  for (std::size_t c = 0; c < 3; ++c) ref[4 * std::size_t{v} + c] = x[4 * std::size_t{v} + c];
}

void remember_rows(const std::vector<std::uint32_t>& nodes, const float* x, std::vector<float>& ref) {
  for (const std::uint32_t v : nodes) remember_row(v, x, ref);
}

// Node v has moved more than kPairDrift from its pair reference (NaN counts as moved).
bool drifted(const State& s, std::uint32_t v) {
  const std::size_t j = 4 * std::size_t{v};
  const float* x = s.x.data();
  const float* p = s.work.pair_ref_x.data();
  const float ex = x[j] - p[j], ey = x[j + 1] - p[j + 1], ez = x[j + 2] - p[j + 2];
  return !(ex * ex + ey * ey + ez * ez <= kPairDrift * kPairDrift);
}

void clear_tool(State& s) {
  s.device_force_n.setZero();
  s.tissue_force_n.setZero();
  s.tool_contact_count = 0;
  s.in_contact = false;
}

// The coupling force at the current tissue positions: the proxy moves with the weighted contact
// point since the tick began, F = K (proxy - device) + damping, zero once it would pull, clamped.
void coupling_force(const Model& m, State& s) {
  Vec3 q = Vec3::Zero();
  for (std::size_t i = 0; i < s.tool_contact_count; ++i) {
    const ToolContact& tc = s.tool_contacts[i];
    for (std::size_t j = 0; j < 3; ++j) q += static_cast<double>(tc.w[j]) * node(s, m.triangles[tc.triangle][j]);
  }
  const Vec3 xd = s.tool.device_position_m;
  const Vec3 p = s.proxy_tick_m + (q - s.contact_origin_m);
  Vec3 force = s.coupling_stiffness_used_n_per_m * (p - xd) + s.coupling_damping_force_n;
  if ((p - xd).dot(s.proxy_tick_m - xd) <= 0.0 || !force.allFinite()) force.setZero();
  const double fmax = std::max(0.0, s.haptic.max_force_n);
  if (force.norm() > fmax) force *= fmax / force.norm();
  s.proxy_position_m = p;
  s.device_force_n = force;
  s.tissue_force_n = -force;
}

// ---- The phases of update_tool_contact, in the order it runs them. ----

// Whether the tool takes part this tick: active, with shapes, a finite pose, and a surface to touch.
bool tool_usable(const Model& m, const ToolInput& tool) {
  return tool.active && tool.shape_count > 0 && !m.bvh.empty() && tool.device_position_m.allFinite() &&
         tool.device_rotation.allFinite();
}

// The tool of this tick in world orientation: shape k spans at + a[k] to at + b[k] for the tool frame
// origin at `at` (the device, the previous proxy or the proxy being placed).
struct ToolFrame {
  std::size_t shapes = 0;                         // used entries below, <= kMaxToolShapes
  std::array<Vec3, kMaxToolShapes> a, b, ab;      // shape ends and b - a, world orientation [m]
  std::array<double, kMaxToolShapes> radius_m{};  // shape radii [m]
  Vec3 device_m = Vec3::Zero();                   // device position [m]
  Vec3 previous_proxy_m = Vec3::Zero();           // last tick's proxy, or the device if there was none [m]
};

ToolFrame tool_frame(const State& s) {
  const ToolInput& tool = s.tool;
  ToolFrame f;
  f.shapes = std::min(tool.shape_count, kMaxToolShapes);
  for (std::size_t k = 0; k < f.shapes; ++k) {
    f.a[k] = tool.device_rotation * tool.shapes[k].a_m;
    f.b[k] = tool.device_rotation * tool.shapes[k].b_m;
    f.ab[k] = f.b[k] - f.a[k];
    f.radius_m[k] = tool.shapes[k].radius_m;
  }
  f.device_m = tool.device_position_m;
  f.previous_proxy_m = s.proxy_valid ? s.proxy_position_m : f.device_m;
  return f;
}

// Broad phase: each shape cut into pieces about one reach long (a 4 cm shaft's own box would hold
// the whole cavity), each piece's box covering it at the device and at the previous proxy, grown
// by radius + skin; a triangle found by several pieces is kept once (stamps). Returns the number of
// candidates written to scratch.candidates.
std::size_t collect_candidates(const Model& m, State& s, const ToolFrame& tool) {
  ContactScratch& sc = s.scratch;
  if (++sc.stamp == 0) {
    std::fill(sc.triangle_stamp.begin(), sc.triangle_stamp.end(), 0u);
    sc.stamp = 1;
  }
  std::size_t cand = 0;
  for (std::size_t k = 0; k < tool.shapes; ++k) {
    const double r = tool.radius_m[k] + tool_skin(tool.radius_m[k]);
    const Vec3 &a = tool.a[k], &ab = tool.ab[k];
    const int pieces = std::clamp(static_cast<int>(std::ceil(ab.norm() / (2.0 * r))), 1, 64);
    for (int i = 0; i < pieces; ++i) {
      Box q{{1e30f, 1e30f, 1e30f}, {-1e30f, -1e30f, -1e30f}};
      for (const Vec3* origin : {&tool.device_m, &tool.previous_proxy_m}) {
        grow(q, *origin + a + ab * (static_cast<double>(i) / pieces), r);
        grow(q, *origin + a + ab * (static_cast<double>(i + 1) / pieces), r);
      }
      const std::size_t found = query_bvh(m, s.work.bvh_boxes, q, sc.query);
      const std::size_t kept = std::min(found, kMaxToolContacts);
      s.dropped_contacts += found - kept;
      for (std::size_t j = 0; j < kept; ++j) {
        const std::uint32_t t = sc.query[j];
        if (sc.triangle_stamp[t] == sc.stamp) continue;
        sc.triangle_stamp[t] = sc.stamp;
        if (cand == kMaxToolContacts) {
          ++s.dropped_contacts;
          continue;
        }
        sc.candidates[cand++] = t;
      }
    }
  }
  return cand;
}

// True when shape k with the tool frame at `at` is certainly farther than radius + margin from
// candidate i (its bounding sphere, from classify_sides).
bool far(const ContactScratch& sc, const ToolFrame& tool, std::size_t i, std::size_t k, const Vec3& at, double margin) {
  const Vec3 a = at + tool.a[k];
  const Vec3& ab = tool.ab[k];
  const Vec3& centre = sc.centre_m[i];
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((centre - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (centre - (a + t * ab)).norm() - sc.reach_m[i] > tool.radius_m[k] + margin;
}

// Per candidate: bounding sphere (cheap reject), normal (the tissue does not move while the proxy is
// placed) and, per shape, which side the tool belongs on: the previous proxy's side of the
// triangle's plane (so a thin surface is never crossed).
void classify_sides(const Model& m, State& s, const ToolFrame& tool, std::size_t cand) {
  ContactScratch& sc = s.scratch;
  const Vec3& prev = tool.previous_proxy_m;
  for (std::size_t i = 0; i < cand; ++i) {
    const auto& tri = m.triangles[sc.candidates[i]];
    const Vec3 a = node(s, tri[0]), b = node(s, tri[1]), c = node(s, tri[2]);
    const Vec3 centre = (a + b + c) / 3.0;
    sc.centre_m[i] = centre;
    sc.reach_m[i] =
        std::sqrt(std::max({(a - centre).squaredNorm(), (b - centre).squaredNorm(), (c - centre).squaredNorm()}));
    const Vec3 n = unit_normal(a, b, c);
    sc.normal[i] = n;
    sc.fluid_mask[i] = 0;
    for (std::size_t k = 0; k < tool.shapes; ++k) {
      const Vec3 qa = prev + tool.a[k], qb = prev + tool.b[k];
      // Near the previous proxy: the side of the closest features; far from it, the side of the
      // shape's middle (the closest-feature test costs a segment-triangle distance).
      bool fluid;
      if (far(sc, tool, i, k, prev, tool_skin(tool.radius_m[k]))) {
        fluid = (0.5 * (qa + qb) - a).dot(n) <= 0.0;
      } else {
        const SegmentTriangle ref = closest_segment_triangle(qa, qb, a, b, c);
        fluid = (ref.on_segment - ref.on_triangle.point).dot(n) <= 0.0;
      }
      if (fluid) sc.fluid_mask[i] |= 1u << k;
    }
  }
}

// God-object: start at the device and push the tool out of every triangle it sinks into, on its
// own side, in Gauss-Seidel sweeps. Returns the proxy (tool frame origin) [m].
Vec3 place_proxy(const Model& m, State& s, const ToolFrame& tool, std::size_t cand) {
  const ContactScratch& sc = s.scratch;
  const Vec3& prev = tool.previous_proxy_m;
  Vec3 p = tool.device_m;
  s.proxy_sweeps = 0;
  bool converged = false;
  for (int sweep = 0; sweep < kProxySweeps; ++sweep) {
    bool moved = false;
    double largest_push2 = 0.0;
    ++s.proxy_sweeps;
    for (std::size_t i = 0; i < cand; ++i) {
      const auto& tri = m.triangles[sc.candidates[i]];
      const Vec3 a = node(s, tri[0]), b = node(s, tri[1]), c = node(s, tri[2]);
      const Vec3& n = sc.normal[i];
      for (std::size_t k = 0; k < tool.shapes; ++k) {
        if (!(sc.fluid_mask[i] & (1u << k))) continue;
        const double radius = tool.radius_m[k];
        const Vec3 pa = p + tool.a[k], pb = p + tool.b[k];
        // Far away and wholly on the fluid side of the plane: nothing to do.
        if (far(sc, tool, i, k, p, 0.0) && (pa - a).dot(n) <= 0.0 && (pb - a).dot(n) <= 0.0) continue;
        const SegmentTriangle st = closest_segment_triangle(pa, pb, a, b, c);
        const Vec3 gap = st.on_segment - st.on_triangle.point;  // triangle -> tool
        const double side = gap.dot(n);
        Vec3 push = Vec3::Zero();
        if (side <= 0.0 && st.distance_m < radius) {
          push = st.distance_m > 1e-9 ? Vec3(gap / st.distance_m * (radius - st.distance_m)) : Vec3(-n * radius);
        } else if (side > 0.0) {
          // Behind the plane: if the path from the previous proxy passed through this face, the tool
          // went through the surface; back out along the face normal (god-object).
          const Vec3 qa = prev + tool.a[k], qb = prev + tool.b[k];
          const bool crossed = closest_segment_triangle(qa, pa, a, b, c).distance_m <= 1e-12 ||
                               closest_segment_triangle(qb, pb, a, b, c).distance_m <= 1e-12 ||
                               (gap - side * n).norm() <= 1e-9 + 1e-6 * radius;
          if (crossed) push = -n * (side + radius);
        }
        if (push.squaredNorm() > 1e-24) {
          p += push;
          moved = true;
          largest_push2 = std::max(largest_push2, push.squaredNorm());
        }
      }
    }
    // Settled: no push left, or only ones far below what the hand can feel (tiny fan triangles
    // at a pathology's tip trade pushes of nanometres for many sweeps).
    if (!moved || largest_push2 <= kProxyTolerance * kProxyTolerance) {
      converged = true;
      break;
    }
  }
  // Still pushed back and forth after every sweep: the tool is wedged where it does not fit (a gap
  // narrower than the tip, between a pathology and the opposite wall). The last iterate then jumps
  // millimetres between ticks (forces flipping up to the device's maximum); keep the previous
  // proxy, which was clear of the tissue a tick ago, so the coupling pushes the tissue apart.
  if (!converged && s.proxy_valid) {
    p = prev;
    ++s.proxy_unsettled;
  }
  return p;
}

// The contact triangles of weigh_contacts: s.tool_contacts[0, count), weights summing to total.
struct ContactSet {
  std::size_t count = 0;
  double total = 0.0;  // sum of the unnormalised weights [-]
};

// Contacts: triangles within radius + skin of a shape at the proxy p share the tissue force by
// closeness, (radius + skin - distance) / skin of the closest shape, spread over the vertices by the
// closest point's barycentric weights (normalised later by couple()).
ContactSet weigh_contacts(const Model& m, State& s, const ToolFrame& tool, std::size_t cand, const Vec3& p) {
  const ContactScratch& sc = s.scratch;
  ContactSet set;
  for (std::size_t i = 0; i < cand; ++i) {
    const std::uint32_t t = sc.candidates[i];
    const auto& tri = m.triangles[t];
    const Vec3 a = node(s, tri[0]), b = node(s, tri[1]), c = node(s, tri[2]);
    double best = 0.0;
    TrianglePoint where{};
    for (std::size_t k = 0; k < tool.shapes; ++k) {
      const double radius = tool.radius_m[k];
      if (far(sc, tool, i, k, p, tool_skin(radius))) continue;
      const SegmentTriangle st = closest_segment_triangle(p + tool.a[k], p + tool.b[k], a, b, c);
      const double skin = tool_skin(radius);
      const double w = std::clamp((radius + skin - st.distance_m) / skin, 0.0, 1.0);
      if (w > best) {
        best = w;
        where = st.on_triangle;
      }
    }
    if (best <= 0.0) continue;
    ToolContact& tc = s.tool_contacts[set.count++];
    tc.triangle = t;
    tc.w[0] = static_cast<float>(best * where.wa);
    tc.w[1] = static_cast<float>(best * where.wb);
    tc.w[2] = static_cast<float>(best * where.wc);
    set.total += best;
  }
  return set;
}

// Normalises the contact weights to sum to one and returns the weighted contact point [m].
Vec3 normalise_contacts(const Model& m, State& s, const ContactSet& set) {
  const float inv_total = static_cast<float>(1.0 / set.total);
  Vec3 origin = Vec3::Zero();
  for (std::size_t i = 0; i < set.count; ++i) {
    ToolContact& tc = s.tool_contacts[i];
    for (std::size_t j = 0; j < 3; ++j) {
      tc.w[j] *= inv_total;
      origin += static_cast<double>(tc.w[j]) * node(s, m.triangles[tc.triangle][j]);
    }
  }
  return origin;
}

// The coupling on node j is K w_j (w summed over its triangles); rows were planned for K * share, so
// a small patch gets a softer K rather than an unstable one. Returns that patch limit [N/m], or
// `otherwise` when no node carries weight. Leaves scratch.node_weight zero.
double patch_stiffness_limit(const Model& m, State& s, std::size_t count, double otherwise) {
  std::vector<float>& weight = s.scratch.node_weight;
  for (std::size_t i = 0; i < count; ++i) {
    const ToolContact& tc = s.tool_contacts[i];
    for (std::size_t j = 0; j < 3; ++j) weight[m.triangles[tc.triangle][j]] += tc.w[j];
  }
  float w_max = 0.0f;
  for (std::size_t i = 0; i < count; ++i)
    for (const std::uint32_t v : m.triangles[s.tool_contacts[i].triangle]) w_max = std::max(w_max, weight[v]);
  for (std::size_t i = 0; i < count; ++i)
    for (const std::uint32_t v : m.triangles[s.tool_contacts[i].triangle]) weight[v] = 0.0f;
  return w_max > 0.0f ? m.options.coupling_stiffness_n_per_m * m.options.coupling_node_share / w_max : otherwise;
}

// Virtual coupling, limited by passivity, the model's planned K and the contact patch; the force
// itself is evaluated every substep (accumulate_contact_forces) with the proxy riding on its
// contact points. Places the proxy at p and sets the tick's coupling (or clears it without contact).
void couple(const Model& m, State& s, const ToolFrame& tool, const Vec3& p, const ContactSet& set, double tick_s) {
  const double k = coupling_stiffness_limit(s.haptic, tick_s, m.options.coupling_stiffness_n_per_m);
  const Vec3 proxy_velocity = s.proxy_valid ? Vec3((p - s.proxy_tick_m) / tick_s) : Vec3::Zero();
  s.proxy_tick_m = p;
  s.proxy_position_m = p;
  s.proxy_valid = true;
  if (set.count == 0 || set.total <= 0.0 || (p - tool.device_m).squaredNorm() == 0.0) {
    clear_tool(s);
    return;
  }
  const double b =
      std::clamp(s.haptic.coupling_damping_n_s_per_m, 0.0, std::max(0.0, s.haptic.device_damping_n_s_per_m));
  s.coupling_damping_force_n = b * (proxy_velocity - s.tool.device_velocity_m_s);
  if (!s.coupling_damping_force_n.allFinite()) s.coupling_damping_force_n.setZero();
  s.in_contact = true;
  s.tool_contact_count = set.count;
  s.contact_origin_m = normalise_contacts(m, s, set);
  s.coupling_stiffness_used_n_per_m = std::min(k, patch_stiffness_limit(m, s, set.count, k));
  coupling_force(m, s);
}

// The vertex's nearest few wall faces only: it can cross no other before the next re-pairing (a
// polyp's base has hundreds of fine wall faces within reach; pairing them all would fill the pair
// buffer). Candidates: wall triangles within the reach of a slice period's motion, or that the
// vertex is already behind (up to kPathologyMaxDepth); never a fused neighbour. Kept nearest first
// (ties by triangle index); returns how many. The BVH is walked depth first in query_bvh's order,
// so ties at a full list resolve as they always have; a subtree, or a triangle, whose box lies
// farther than the reach (or than the farthest of a full list) holds nothing that could be kept,
// and is skipped without its closest points.
struct NearFace {
  double distance;
  std::uint32_t triangle;
};

// Squared distance [m^2] from p to box b: a lower bound of the squared distance to whatever b holds.
double point_box_distance2(const Box& b, const Vec3& p) {
  double d2 = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    const double gap = std::max({static_cast<double>(b.lo[k]) - p[k], p[k] - static_cast<double>(b.hi[k]), 0.0});
    d2 += gap * gap;
  }
  return d2;
}

// The box of triangle tri at positions x (4 floats per node).
Box triangle_box(const float* x, const std::array<std::uint32_t, 3>& tri) {
  Box b;
  for (std::size_t k = 0; k < 3; ++k) {
    const float a = x[4 * std::size_t{tri[0]} + k], c = x[4 * std::size_t{tri[1]} + k],
                e = x[4 * std::size_t{tri[2]} + k];
    b.lo[k] = std::min({a, c, e});
    b.hi[k] = std::max({a, c, e});
  }
  return b;
}

std::size_t nearest_wall_faces(const Model& m, State& s, std::uint32_t v, const Vec3& x,
                               std::array<NearFace, kPairsPerNode>& nearest) {
  ContactScratch& sc = s.scratch;
  // Mark v's fused neighbours (close at rest: never contacts), so each candidate is one lookup.
  if (++sc.fused_mark == 0) {
    std::fill(sc.fused_stamp.begin(), sc.fused_stamp.end(), 0u);
    std::fill(sc.fused_subtree_stamp.begin(), sc.fused_subtree_stamp.end(), 0u);
    sc.fused_mark = 1;
  }
  for (std::uint32_t k = m.fused_subtree_begin[v]; k < m.fused_subtree_begin[v + 1]; ++k)
    sc.fused_subtree_stamp[m.fused_subtrees[k]] = sc.fused_mark;
  for (std::uint32_t k = m.fused_begin[v]; k < m.fused_begin[v + 1]; ++k)
    sc.fused_stamp[m.fused_triangles[k]] = sc.fused_mark;
  std::size_t kept = 0;
  const auto limit2 = [&] {
    const double limit = kept == kPairsPerNode ? nearest[kept - 1].distance : kPathologyReach;
    return limit * limit * kBoundSlack;
  };
  std::uint32_t stack[64];
  std::size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t i = stack[--top];
    if (!m.bvh_has_wall[i] || sc.fused_subtree_stamp[i] == sc.fused_mark ||
        point_box_distance2(s.work.bvh_boxes[i], x) > limit2())
      continue;
    const BvhNode& bn = m.bvh[i];
    if (bn.count == 0) {
      if (top + 2 <= 64) {  // depth is log2(t/4) + 1 for median splits, far below 64
        stack[top++] = bn.right;
        stack[top++] = bn.first;
      }
      continue;
    }
    for (std::uint32_t k = bn.first; k < bn.first + bn.count; ++k) {
      const std::uint32_t t = m.bvh_triangles[k];
      const auto& tri = m.triangles[t];
      if (m.triangle_group[t] != 0 || tri[0] == v || tri[1] == v || tri[2] == v) continue;
      if (sc.fused_stamp[t] == sc.fused_mark) continue;
      if (point_box_distance2(triangle_box(s.x.data(), tri), x) > limit2()) continue;
      const TrianglePoint now = closest_on_triangle(x, node(s, tri[0]), node(s, tri[1]), node(s, tri[2]));
      const double d = (now.point - x).norm();
      if (d > kPathologyReach) continue;
      if (kept == kPairsPerNode && !(d < nearest[kept - 1].distance)) continue;
      // Insert in distance order (ties by triangle index), dropping the farthest when full.
      std::size_t at = kept < kPairsPerNode ? kept++ : kPairsPerNode - 1;
      while (at > 0 &&
             (d < nearest[at - 1].distance || (d == nearest[at - 1].distance && t < nearest[at - 1].triangle))) {
        nearest[at] = nearest[at - 1];
        --at;
      }
      nearest[at] = {d, t};
    }
  }
  return kept;
}

}  // namespace

double coupling_stiffness_limit(const HapticParams& h, double tick_s, double planned) {
  const double b = std::max(0.0, h.device_damping_n_s_per_m);
  const double virtual_b = std::clamp(h.coupling_damping_n_s_per_m, 0.0, b);
  const double margin = std::clamp(h.passivity_margin, 0.0, 1.0);
  const double passive = margin * 2.0 * (b - virtual_b) / tick_s;
  const double k = std::min({std::max(0.0, h.coupling_stiffness_n_per_m), passive, planned});
  return std::isfinite(k) ? k : 0.0;
}

void maintain_bvh(const Model& m, State& s) {
  if (m.bvh.empty()) return;
  // One pass over the free collision nodes (fixed ones never move): has one left the margin the boxes
  // were refit with, or has a wall node drifted past kPairDrift since the wall's pair epoch began?
  // (NaN counts as moved.) Positions set by hand (set_position clears bvh_fresh) begin a new epoch
  // too. A pathology vertex's own drift is measured from where it was last paired
  // (update_pathology_pairs).
  bool stale = !s.work.bvh_fresh, new_epoch = stale || s.work.pair_epoch == 0;
  const float limit2 = kBvhMargin * kBvhMargin;
  const float* x = s.x.data();
  const float* r = s.work.bvh_ref_x.data();
  for (const std::uint32_t v : m.moving_collide_nodes) {
    const std::size_t j = 4 * std::size_t{v};
    const float dx = x[j] - r[j], dy = x[j + 1] - r[j + 1], dz = x[j + 2] - r[j + 2];
    stale |= !(dx * dx + dy * dy + dz * dz <= limit2);
    new_epoch |= m.node_group[v] == 0 && drifted(s, v);
  }
  if (new_epoch) {
    for (const std::uint32_t v : m.moving_collide_nodes)
      if (m.node_group[v] == 0) remember_row(v, x, s.work.pair_ref_x);
    ++s.work.pair_epoch;
  }
  if (!stale) return;
  refit_bvh(m, x, kBvhMargin, s.work.bvh_boxes);
  remember_rows(m.collide_nodes, x, s.work.bvh_ref_x);
  s.work.bvh_fresh = true;
  ++s.bvh_refits;
}

void update_tool_contact(const Model& m, State& s, double tick_s) {
  if (!tool_usable(m, s.tool)) {
    clear_tool(s);
    s.proxy_valid = false;
    return;
  }
  const ToolFrame tool = tool_frame(s);
  const std::size_t cand = collect_candidates(m, s, tool);
  s.tool_candidate_count = cand;
  classify_sides(m, s, tool, cand);
  const Vec3 p = place_proxy(m, s, tool, cand);
  const ContactSet set = weigh_contacts(m, s, tool, cand, p);
  couple(m, s, tool, p, set, tick_s);
}

void update_pathology_pairs(const Model& m, State& s) {
  // One slice of the pathology's collision nodes per tick (every node looked at each
  // kPathologySlices ticks, the cost spread evenly so no tick carries it all).
  const std::size_t slice = static_cast<std::size_t>(s.ticks % kPathologySlices);
  const bool usable = m.options.pathology_contact_n_per_m > 0.0 && !m.bvh.empty();
  // A vertex's pairs still hold while neither it nor the wall has moved more than kPairDrift since
  // it was paired: the whole slice is re-paired in a new wall epoch, else only its vertices that
  // drifted (the rest keep their pairs).
  const bool wall_moved = s.work.slice_epoch[slice] != s.work.pair_epoch;
  const auto in_slice = [&](std::size_t i) {
    const std::uint32_t v = m.collide_nodes[i];
    return m.node_group[v] != 0 && m.inv_mass_per_kg[v] > 0.0;
  };
  bool any = wall_moved;
  for (std::size_t i = slice; usable && !any && i < m.collide_nodes.size(); i += kPathologySlices)
    any = in_slice(i) && drifted(s, m.collide_nodes[i]);
  if (!any) return;
  s.work.slice_epoch[slice] = s.work.pair_epoch;
  ++s.pair_slice_updates;
  PathologyPair* pairs = s.work.pathology_pairs.data() + slice * kPairsPerSlice;
  // The slice's pairs so far, in its vertices' order: those kept are copied back in place.
  const std::size_t old_count = s.work.slice_pair_count[slice];
  std::copy(pairs, pairs + old_count, s.scratch.old_pairs.begin());
  std::size_t count = 0, cursor = 0;
  if (usable) {
    for (std::size_t i = slice; i < m.collide_nodes.size(); i += kPathologySlices) {
      if (!in_slice(i)) continue;
      const std::uint32_t v = m.collide_nodes[i];
      const bool repair = wall_moved || drifted(s, v);
      for (; cursor < old_count && s.scratch.old_pairs[cursor].node == v; ++cursor)
        if (!repair && count < kPairsPerSlice) pairs[count++] = s.scratch.old_pairs[cursor];
      if (!repair) continue;
      remember_row(v, s.x.data(), s.work.pair_ref_x);
      ++s.pair_vertex_updates;
      const Vec3 x = node(s, v);
      if (!std::isfinite(x.squaredNorm())) continue;  // a blown-up tick: restored, nothing to pair
      std::array<NearFace, kPairsPerNode> nearest;
      const std::size_t kept = nearest_wall_faces(m, s, v, x, nearest);
      for (std::size_t k = 0; k < kept; ++k) {
        if (count == kPairsPerSlice) {
          ++s.dropped_contacts;
          continue;
        }
        pairs[count++] = {v, nearest[k].triangle};
      }
    }
  }
  s.work.slice_pair_count[slice] = count;
  s.pathology_pair_count = 0;
  for (const std::size_t c : s.work.slice_pair_count) s.pathology_pair_count += c;
}

void accumulate_contact_forces(const Model& m, State& s) {
  float* f = s.f.data();
  // The tool's force on the tissue, re-evaluated at this substep, spread over the contact triangles.
  if (s.in_contact) {
    coupling_force(m, s);
    const Vec3 load = s.contact_load_scale * s.tissue_force_n;
    const float tf[3] = {static_cast<float>(load.x()), static_cast<float>(load.y()), static_cast<float>(load.z())};
    for (std::size_t i = 0; i < s.tool_contact_count; ++i) {
      const ToolContact& tc = s.tool_contacts[i];
      for (std::size_t j = 0; j < 3; ++j)
        for (std::size_t k = 0; k < 3; ++k) f[4 * std::size_t{m.triangles[tc.triangle][j]} + k] += tc.w[j] * tf[k];
    }
  }
  // Pathology vertex behind a cavity triangle (tissue side, face region): penalty k * depth. First
  // the active pairs and each node's summed weight in them: a wall node under a polyp's base can sit
  // in dozens of pairs, and its stable step was planned for one k, not their sum (docs/physics.md,
  // Design decisions).
  const double kp = m.options.pathology_contact_n_per_m * s.contact_load_scale;
  std::size_t active = 0;
  for (std::size_t slice = 0; slice < kPathologySlices; ++slice)
    for (std::size_t i = 0; i < s.work.slice_pair_count[slice]; ++i) {
      const std::size_t index = slice * kPairsPerSlice + i;
      const PathologyPair& pp = s.work.pathology_pairs[index];
      const auto& tri = m.triangles[pp.triangle];
      const Vec3 a = node(s, tri[0]), b = node(s, tri[1]), c = node(s, tri[2]), x = node(s, pp.node);
      const TrianglePoint cp = closest_on_triangle(x, a, b, c);
      if (!(cp.wa > 0.0 && cp.wb > 0.0 && cp.wc > 0.0)) continue;
      const Vec3 n = unit_normal(a, b, c);
      const double depth = (x - cp.point).dot(n);
      if (!(depth > 0.0 && depth < kPathologyMaxDepth)) continue;
      PairContact& pc = s.scratch.pair_contacts[active++];
      pc = {static_cast<std::uint32_t>(index),
            static_cast<float>(depth),
            {static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())},
            {static_cast<float>(cp.wa), static_cast<float>(cp.wb), static_cast<float>(cp.wc)}};
      s.scratch.node_weight[pp.node] += 1.0f;
      for (std::size_t j = 0; j < 3; ++j) s.scratch.node_weight[tri[j]] += pc.w[j];
    }
  // Each pair's force is divided by the largest summed weight among its nodes: equal and opposite
  // within the pair, and no node takes more than the one k its stable step was planned for.
  for (std::size_t i = 0; i < active; ++i) {
    const PairContact& pc = s.scratch.pair_contacts[i];
    const PathologyPair& pp = s.work.pathology_pairs[pc.pair];
    const auto& tri = m.triangles[pp.triangle];
    const float share = std::max({1.0f, s.scratch.node_weight[pp.node], s.scratch.node_weight[tri[0]],
                                  s.scratch.node_weight[tri[1]], s.scratch.node_weight[tri[2]]});
    const float push = static_cast<float>(kp) * pc.depth_m / share;  // the triangle into the wall, the vertex out
    for (std::size_t k = 0; k < 3; ++k) {
      f[4 * std::size_t{pp.node} + k] -= push * pc.n[k];
      for (std::size_t j = 0; j < 3; ++j) f[4 * std::size_t{tri[j]} + k] += pc.w[j] * push * pc.n[k];
    }
  }
  for (std::size_t i = 0; i < active; ++i) {
    const PathologyPair& pp = s.work.pathology_pairs[s.scratch.pair_contacts[i].pair];
    s.scratch.node_weight[pp.node] = 0.0f;
    for (const std::uint32_t v : m.triangles[pp.triangle]) s.scratch.node_weight[v] = 0.0f;
  }
}

}  // namespace hysim::physics
