// Mesh topology report and BVH-accelerated self-intersection test (see mesh_check.hpp).
#include "pathology/mesh_check.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace hysim::pathology {
namespace {

// Union-find over dense indices, path halving.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), std::size_t{0}); }
  std::size_t find(std::size_t i) {
    while (parent_[i] != i) {
      parent_[i] = parent_[parent_[i]];
      i = parent_[i];
    }
    return i;
  }
  void unite(std::size_t a, std::size_t b) { parent_[find(a)] = find(b); }

 private:
  std::vector<std::size_t> parent_;
};

struct HalfEdge {
  std::uint64_t key;  // min << 32 | max
  std::uint32_t from;
  std::uint32_t to;
  std::uint32_t triangle;
};

std::uint64_t edge_key(std::uint32_t a, std::uint32_t b) {
  const std::uint32_t lo = std::min(a, b);
  const std::uint32_t hi = std::max(a, b);
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

double triangle_quality(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double area = 0.5 * (b - a).cross(c - a).norm();
  const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return longest > 0.0 ? area / longest : 0.0;
}

}  // namespace

long MeshReport::euler_characteristic() const {
  return static_cast<long>(vertices - unused_vertices) - static_cast<long>(edges) + static_cast<long>(faces);
}

bool MeshReport::closed_oriented_manifold() const {
  return invalid_triangles.empty() && faces > 0 && closed() && manifold() && consistently_oriented &&
         volume_m3.has_value() && *volume_m3 > 0.0;
}

std::string MeshReport::summary() const {
  std::ostringstream out;
  if (faces == 0) return "mesh has no triangles";
  if (!invalid_triangles.empty()) {
    out << invalid_triangles.size() << " triangle(s) index a vertex out of range (first: triangle "
        << invalid_triangles.front() << ")";
  } else if (!non_manifold_edges.empty()) {
    out << non_manifold_edges.size()
        << " non-manifold edge(s) shared by more than two triangles (first: " << non_manifold_edges.front()[0] << "-"
        << non_manifold_edges.front()[1] << ")";
  } else if (!non_manifold_vertices.empty()) {
    out << non_manifold_vertices.size() << " non-manifold vertex/vertices (first: " << non_manifold_vertices.front()
        << ")";
  } else if (!boundary_loops.empty()) {
    out << "mesh is open: " << boundary_loops.size() << " boundary loop(s), first with "
        << boundary_loops.front().size() << " vertices";
  } else if (!consistently_oriented) {
    out << "triangles are not consistently oriented";
  } else if (volume_m3 && *volume_m3 <= 0.0) {
    out << "triangles face inward (enclosed volume " << *volume_m3 * 1e9 << " mm^3 is not positive)";
  } else if (!degenerate_triangles.empty()) {
    out << degenerate_triangles.size() << " degenerate triangle(s) (first: " << degenerate_triangles.front() << ")";
  } else {
    out << "ok";
  }
  return out.str();
}

MeshReport check_mesh(const TriangleMesh& mesh, double degenerate_ratio) {
  MeshReport report;
  const std::size_t n = mesh.vertex_count();
  report.vertices = n;
  report.faces = mesh.triangle_count();

  // Valid triangles only take part in the topology.
  std::vector<std::uint32_t> valid;
  valid.reserve(mesh.triangle_count());
  std::vector<char> used(n, 0);
  for (std::uint32_t t = 0; t < mesh.triangle_count(); ++t) {
    const Triangle& tri = mesh.triangles[t];
    if (tri[0] >= n || tri[1] >= n || tri[2] >= n) {
      report.invalid_triangles.push_back(t);
      continue;
    }
    valid.push_back(t);
    for (auto v : tri) used[v] = 1;
    const bool repeated = tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2];
    if (repeated || triangle_quality(mesh.vertices_m[tri[0]], mesh.vertices_m[tri[1]], mesh.vertices_m[tri[2]]) <
                        degenerate_ratio) {
      report.degenerate_triangles.push_back(t);
    }
  }
  report.unused_vertices = static_cast<std::size_t>(std::count(used.begin(), used.end(), 0));

  // Half-edges grouped by undirected edge.
  std::vector<HalfEdge> half;
  half.reserve(3 * valid.size());
  for (auto t : valid) {
    const Triangle& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tri[static_cast<std::size_t>(k)];
      const std::uint32_t b = tri[static_cast<std::size_t>((k + 1) % 3)];
      if (a == b) continue;
      half.push_back({edge_key(a, b), a, b, t});
    }
  }
  std::sort(half.begin(), half.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.key != y.key ? x.key < y.key : x.triangle < y.triangle;
  });

  DisjointSets faces_sets(mesh.triangle_count());
  std::vector<HalfEdge> boundary;
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i;
    while (j < half.size() && half[j].key == half[i].key) ++j;
    const std::size_t count = j - i;
    ++report.edges;
    if (count == 1) {
      boundary.push_back(half[i]);
    } else if (count == 2) {
      if (half[i].from == half[i + 1].from) report.consistently_oriented = false;
    } else {
      report.non_manifold_edges.push_back(
          {static_cast<std::uint32_t>(half[i].key >> 32), static_cast<std::uint32_t>(half[i].key & 0xffffffffu)});
    }
    for (std::size_t k = 1; k < count; ++k) faces_sets.unite(half[i].triangle, half[i + k].triangle);
    i = j;
  }
  {
    std::vector<char> root(mesh.triangle_count(), 0);
    for (auto t : valid) root[faces_sets.find(t)] = 1;
    report.components = static_cast<std::size_t>(std::count(root.begin(), root.end(), 1));
  }

  // Non-manifold vertices: the triangles around a vertex must form one fan (edge-connected at it).
  std::vector<std::uint32_t> start(n + 1, 0);
  for (auto t : valid)
    for (auto v : mesh.triangles[t]) ++start[v + 1];
  for (std::size_t v = 0; v < n; ++v) start[v + 1] += start[v];
  std::vector<std::uint32_t> incident(start[n]);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (auto t : valid)
      for (auto v : mesh.triangles[t]) incident[fill[v]++] = t;
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> seen;  // neighbour vertex -> local fan index
  for (std::uint32_t v = 0; v < n; ++v) {
    const std::uint32_t begin = start[v];
    const std::uint32_t count = start[v + 1] - begin;
    if (count < 2) continue;
    DisjointSets fan(count);
    seen.clear();
    for (std::uint32_t k = 0; k < count; ++k) {
      for (auto u : mesh.triangles[incident[begin + k]]) {
        if (u == v) continue;
        auto it = std::find_if(seen.begin(), seen.end(), [u](const auto& s) { return s.first == u; });
        if (it == seen.end()) {
          seen.emplace_back(u, k);
        } else {
          fan.unite(k, it->second);
        }
      }
    }
    const std::size_t root = fan.find(0);
    for (std::uint32_t k = 1; k < count; ++k) {
      if (fan.find(k) != root) {
        report.non_manifold_vertices.push_back(v);
        break;
      }
    }
  }

  // Boundary loops, each followed along the direction its triangles give it.
  std::sort(boundary.begin(), boundary.end(),
            [](const HalfEdge& x, const HalfEdge& y) { return x.from != y.from ? x.from < y.from : x.to < y.to; });
  std::vector<char> taken(boundary.size(), 0);
  auto first_outgoing = [&](std::uint32_t from) -> std::size_t {
    auto it = std::lower_bound(boundary.begin(), boundary.end(), from,
                               [](const HalfEdge& e, std::uint32_t f) { return e.from < f; });
    for (; it != boundary.end() && it->from == from; ++it) {
      const auto idx = static_cast<std::size_t>(it - boundary.begin());
      if (!taken[idx]) return idx;
    }
    return boundary.size();
  };
  for (std::size_t s = 0; s < boundary.size(); ++s) {
    if (taken[s]) continue;
    std::vector<std::uint32_t> loop;
    std::size_t e = s;
    while (e < boundary.size() && !taken[e]) {
      taken[e] = 1;
      loop.push_back(boundary[e].from);
      if (boundary[e].to == boundary[s].from) break;
      e = first_outgoing(boundary[e].to);
    }
    report.boundary_loops.push_back(std::move(loop));
  }

  // Enclosed volume by the divergence theorem.
  if (report.closed() && report.non_manifold_edges.empty() && report.invalid_triangles.empty() && report.faces > 0) {
    double six_volume = 0.0;
    for (const Triangle& tri : mesh.triangles) {
      six_volume += mesh.vertices_m[tri[0]].dot(mesh.vertices_m[tri[1]].cross(mesh.vertices_m[tri[2]]));
    }
    report.volume_m3 = six_volume / 6.0;
  }
  return report;
}

double min_triangle_quality(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return 0.0;
  double worst = 1.0;
  const std::size_t n = mesh.vertex_count();
  for (const Triangle& t : mesh.triangles) {
    if (t[0] >= n || t[1] >= n || t[2] >= n) return 0.0;
    worst = std::min(worst, triangle_quality(mesh.vertices_m[t[0]], mesh.vertices_m[t[1]], mesh.vertices_m[t[2]]));
  }
  return worst;
}

// ---------------------------------------------------------------------------------------------
// Triangle-triangle intersection with sign tolerances relative to the pair's size.
namespace {

using Vec2 = Eigen::Vector2d;

double orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) { return (b - a).cross(c - a).dot(d - a); }
double orient2d(const Vec2& a, const Vec2& b, const Vec2& c) {
  const Vec2 u = b - a;
  const Vec2 w = c - a;
  return u.x() * w.y() - u.y() * w.x();
}
int sign_of(double v, double tol) { return v > tol ? 1 : (v < -tol ? -1 : 0); }

struct Tolerance {
  double vol;   // orientation determinant in 3D [m^3]
  double area;  // orientation determinant in 2D [m^2]
};

Vec2 drop_axis(const Vec3& p, int axis) {
  if (axis == 0) return {p.y(), p.z()};
  if (axis == 1) return {p.z(), p.x()};
  return {p.x(), p.y()};
}
int dominant_axis(const Vec3& n) {
  const Vec3 a = n.cwiseAbs();
  if (a.x() >= a.y() && a.x() >= a.z()) return 0;
  return a.y() >= a.z() ? 1 : 2;
}

bool on_segment_2d(const Vec2& p, const Vec2& q, const Vec2& r) {
  return r.x() >= std::min(p.x(), q.x()) && r.x() <= std::max(p.x(), q.x()) && r.y() >= std::min(p.y(), q.y()) &&
         r.y() <= std::max(p.y(), q.y());
}

bool segments_intersect_2d(const Vec2& p, const Vec2& q, const Vec2& r, const Vec2& s, double tol) {
  const int o1 = sign_of(orient2d(p, q, r), tol);
  const int o2 = sign_of(orient2d(p, q, s), tol);
  const int o3 = sign_of(orient2d(r, s, p), tol);
  const int o4 = sign_of(orient2d(r, s, q), tol);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  if (o1 == 0 && on_segment_2d(p, q, r)) return true;
  if (o2 == 0 && on_segment_2d(p, q, s)) return true;
  if (o3 == 0 && on_segment_2d(r, s, p)) return true;
  if (o4 == 0 && on_segment_2d(r, s, q)) return true;
  return false;
}

bool point_in_triangle_2d(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c, double tol) {
  const int s1 = sign_of(orient2d(a, b, p), tol);
  const int s2 = sign_of(orient2d(b, c, p), tol);
  const int s3 = sign_of(orient2d(c, a, p), tol);
  return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
}

bool segment_triangle_2d(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c,
                         const Tolerance& tol) {
  const int axis = dominant_axis((b - a).cross(c - a));
  const Vec2 p2 = drop_axis(p, axis), q2 = drop_axis(q, axis);
  const Vec2 a2 = drop_axis(a, axis), b2 = drop_axis(b, axis), c2 = drop_axis(c, axis);
  return segments_intersect_2d(p2, q2, a2, b2, tol.area) || segments_intersect_2d(p2, q2, b2, c2, tol.area) ||
         segments_intersect_2d(p2, q2, c2, a2, tol.area) || point_in_triangle_2d(p2, a2, b2, c2, tol.area);
}

bool segment_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c, const Tolerance& tol) {
  const int sp = sign_of(orient3d(a, b, c, p), tol.vol);
  const int sq = sign_of(orient3d(a, b, c, q), tol.vol);
  if (sp == 0 && sq == 0) return segment_triangle_2d(p, q, a, b, c, tol);
  if (sp * sq > 0) return false;
  const int s1 = sign_of(orient3d(p, q, a, b), tol.vol);
  const int s2 = sign_of(orient3d(p, q, b, c), tol.vol);
  const int s3 = sign_of(orient3d(p, q, c, a), tol.vol);
  return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
}

Tolerance tolerance_for(std::initializer_list<const Vec3*> points) {
  Vec3 lo = *points.begin()[0], hi = lo;
  for (const Vec3* p : points) {
    lo = lo.cwiseMin(*p);
    hi = hi.cwiseMax(*p);
  }
  const double size = (hi - lo).maxCoeff();
  return {1e-12 * size * size * size, 1e-12 * size * size};
}

bool triangles_intersect_tol(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1,
                             const Vec3& b2, const Tolerance& tol) {
  const int d0 = sign_of(orient3d(a0, a1, a2, b0), tol.vol);
  const int d1 = sign_of(orient3d(a0, a1, a2, b1), tol.vol);
  const int d2 = sign_of(orient3d(a0, a1, a2, b2), tol.vol);
  if ((d0 > 0 && d1 > 0 && d2 > 0) || (d0 < 0 && d1 < 0 && d2 < 0)) return false;
  const int e0 = sign_of(orient3d(b0, b1, b2, a0), tol.vol);
  const int e1 = sign_of(orient3d(b0, b1, b2, a1), tol.vol);
  const int e2 = sign_of(orient3d(b0, b1, b2, a2), tol.vol);
  if ((e0 > 0 && e1 > 0 && e2 > 0) || (e0 < 0 && e1 < 0 && e2 < 0)) return false;
  if (d0 == 0 && d1 == 0 && d2 == 0) {
    // Coplanar: edge crossings or containment in the plane.
    const int axis = dominant_axis((a1 - a0).cross(a2 - a0));
    const std::array<Vec2, 3> a{drop_axis(a0, axis), drop_axis(a1, axis), drop_axis(a2, axis)};
    const std::array<Vec2, 3> b{drop_axis(b0, axis), drop_axis(b1, axis), drop_axis(b2, axis)};
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t j = 0; j < 3; ++j)
        if (segments_intersect_2d(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3], tol.area)) return true;
    return point_in_triangle_2d(a[0], b[0], b[1], b[2], tol.area) ||
           point_in_triangle_2d(b[0], a[0], a[1], a[2], tol.area);
  }
  // The intersection segment of two non-coplanar triangles ends on an edge of one of them.
  return segment_triangle(a0, a1, b0, b1, b2, tol) || segment_triangle(a1, a2, b0, b1, b2, tol) ||
         segment_triangle(a2, a0, b0, b1, b2, tol) || segment_triangle(b0, b1, a0, a1, a2, tol) ||
         segment_triangle(b1, b2, a0, a1, a2, tol) || segment_triangle(b2, b0, a0, a1, a2, tol);
}

// Intersection of two mesh triangles beyond what their shared vertices allow.
bool mesh_triangles_intersect(const TriangleMesh& mesh, const Triangle& ta, const Triangle& tb) {
  const auto& v = mesh.vertices_m;
  int shared = 0;
  std::array<int, 3> in_b{-1, -1, -1};  // for each corner of ta, its position in tb or -1
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      if (ta[i] == tb[j]) {
        in_b[i] = static_cast<int>(j);
        ++shared;
      }
  const Tolerance tol = tolerance_for({&v[ta[0]], &v[ta[1]], &v[ta[2]], &v[tb[0]], &v[tb[1]], &v[tb[2]]});
  if (shared == 0) {
    return triangles_intersect_tol(v[ta[0]], v[ta[1]], v[ta[2]], v[tb[0]], v[tb[1]], v[tb[2]], tol);
  }
  if (shared == 3) return true;  // the same triangle twice
  if (shared == 1) {
    // They may meet only at the common vertex: test each opposite edge against the other triangle.
    std::size_t ia = 0;
    while (in_b[ia] < 0) ++ia;
    const auto ib = static_cast<std::size_t>(in_b[ia]);
    const Vec3& pa = v[ta[(ia + 1) % 3]];
    const Vec3& qa = v[ta[(ia + 2) % 3]];
    const Vec3& pb = v[tb[(ib + 1) % 3]];
    const Vec3& qb = v[tb[(ib + 2) % 3]];
    return segment_triangle(pa, qa, v[tb[0]], v[tb[1]], v[tb[2]], tol) ||
           segment_triangle(pb, qb, v[ta[0]], v[ta[1]], v[ta[2]], tol);
  }
  // Two shared vertices: non-coplanar planes meet exactly in the common edge; coplanar ones overlap
  // when the opposite corners lie on the same side (a fold).
  std::size_t free_a = 0;
  while (in_b[free_a] >= 0) ++free_a;
  std::size_t free_b = 0;
  for (std::size_t j = 0; j < 3; ++j)
    if (tb[j] != ta[0] && tb[j] != ta[1] && tb[j] != ta[2]) free_b = j;
  const Vec3& e0 = v[ta[(free_a + 1) % 3]];
  const Vec3& e1 = v[ta[(free_a + 2) % 3]];
  const Vec3& a = v[ta[free_a]];
  const Vec3& b = v[tb[free_b]];
  if (sign_of(orient3d(e0, e1, a, b), tol.vol) != 0) return false;
  const Vec3 na = (e1 - e0).cross(a - e0);
  const Vec3 nb = (e1 - e0).cross(b - e0);
  return na.dot(nb) > 0.0;
}

struct BvhNode {
  Eigen::AlignedBox3d box;
  std::uint32_t left = 0;   // child index, or first item for a leaf
  std::uint32_t count = 0;  // items in a leaf; 0 for an inner node (children left, left + 1)
};

class TriangleBvh {
 public:
  explicit TriangleBvh(const TriangleMesh& mesh) {
    const std::size_t n = mesh.triangle_count();
    items_.resize(n);
    std::iota(items_.begin(), items_.end(), 0u);
    boxes_.resize(n);
    centroids_.resize(n);
    for (std::size_t t = 0; t < n; ++t) {
      const Triangle& tri = mesh.triangles[t];
      Eigen::AlignedBox3d box(mesh.vertices_m[tri[0]]);
      box.extend(mesh.vertices_m[tri[1]]);
      box.extend(mesh.vertices_m[tri[2]]);
      const double pad = 1e-9 * std::max(box.diagonal().norm(), 1e-12);
      box.min().array() -= pad;
      box.max().array() += pad;
      boxes_[t] = box;
      centroids_[t] = box.center();
    }
    nodes_.reserve(2 * n + 1);
    nodes_.push_back({});
    if (n > 0) build(0, 0, static_cast<std::uint32_t>(n));
  }

  template <class Visit>
  void query(const Eigen::AlignedBox3d& box, Visit&& visit) const {
    if (items_.empty()) return;
    std::uint32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const BvhNode& node = nodes_[stack[--top]];
      if (!node.box.intersects(box)) continue;
      if (node.count > 0) {
        for (std::uint32_t k = node.left; k < node.left + node.count; ++k)
          if (boxes_[items_[k]].intersects(box)) visit(items_[k]);
      } else {
        stack[top++] = node.left;
        stack[top++] = node.left + 1;
      }
    }
  }
  const Eigen::AlignedBox3d& box(std::uint32_t t) const { return boxes_[t]; }

 private:
  void build(std::uint32_t node, std::uint32_t begin, std::uint32_t end) {
    Eigen::AlignedBox3d box;
    for (std::uint32_t k = begin; k < end; ++k) box.extend(boxes_[items_[k]]);
    nodes_[node].box = box;
    if (end - begin <= 4) {
      nodes_[node].left = begin;
      nodes_[node].count = end - begin;
      return;
    }
    Eigen::Index axis = 0;
    box.diagonal().maxCoeff(&axis);
    const std::uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(
        items_.begin() + begin, items_.begin() + mid, items_.begin() + end, [&](std::uint32_t x, std::uint32_t y) {
          return centroids_[x][axis] != centroids_[y][axis] ? centroids_[x][axis] < centroids_[y][axis] : x < y;
        });
    const auto left = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({});
    nodes_.push_back({});
    nodes_[node].left = left;
    nodes_[node].count = 0;
    build(left, begin, mid);
    build(left + 1, mid, end);
  }

  std::vector<std::uint32_t> items_;
  std::vector<Eigen::AlignedBox3d> boxes_;
  std::vector<Vec3> centroids_;
  std::vector<BvhNode> nodes_;
};

}  // namespace

bool triangles_intersect(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1,
                         const Vec3& b2) {
  return triangles_intersect_tol(a0, a1, a2, b0, b1, b2, tolerance_for({&a0, &a1, &a2, &b0, &b1, &b2}));
}

IntersectionReport self_intersections(const TriangleMesh& mesh, std::size_t max_pairs) {
  IntersectionReport report;
  const std::size_t n = mesh.vertex_count();
  for (const Triangle& t : mesh.triangles)
    if (t[0] >= n || t[1] >= n || t[2] >= n) return report;  // check_mesh reports invalid indices
  const TriangleBvh bvh(mesh);
  for (std::uint32_t i = 0; i < mesh.triangle_count(); ++i) {
    bvh.query(bvh.box(i), [&](std::uint32_t j) {
      if (j <= i) return;
      if (mesh_triangles_intersect(mesh, mesh.triangles[i], mesh.triangles[j])) {
        ++report.pair_count;
        if (report.pairs.size() < max_pairs) report.pairs.emplace_back(i, j);
      }
    });
  }
  return report;
}

}  // namespace hysim::pathology
