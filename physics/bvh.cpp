#include "physics/bvh.hpp"

#include <algorithm>
#include <vector>

namespace hysim::physics {

namespace {

struct Builder {
  Model& m;
  std::vector<std::array<double, 3>> centroid;

  // Builds the subtree over bvh_triangles[first, first + count) in preorder; returns its index.
  std::uint32_t build(std::uint32_t first, std::uint32_t count) {
    const auto index = static_cast<std::uint32_t>(m.bvh.size());
    m.bvh.push_back({});
    if (count <= 4) {
      m.bvh[index] = {first, count, 0};
      return index;
    }
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (std::uint32_t i = first; i < first + count; ++i)
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], centroid[m.bvh_triangles[i]][c]);
        hi[c] = std::max(hi[c], centroid[m.bvh_triangles[i]][c]);
      }
    int axis = 0;
    for (int c = 1; c < 3; ++c)
      if (hi[c] - lo[c] > hi[axis] - lo[axis]) axis = c;
    const std::uint32_t half = count / 2;
    auto begin = m.bvh_triangles.begin() + first;
    std::nth_element(begin, begin + half, begin + count, [&](std::uint32_t x, std::uint32_t y) {
      return centroid[x][axis] < centroid[y][axis] || (centroid[x][axis] == centroid[y][axis] && x < y);
    });
    build(first, half);
    const std::uint32_t right = build(first + half, count - half);
    m.bvh[index] = {index + 1, 0, right};
    return index;
  }
};

}  // namespace

void build_bvh(Model& m) {
  m.bvh.clear();
  m.bvh_triangles.clear();
  for (std::size_t t = 0; t < m.triangle_count(); ++t)
    if (m.triangle_flags[t] & kTriangleCollide) m.bvh_triangles.push_back(static_cast<std::uint32_t>(t));
  if (m.bvh_triangles.empty()) return;
  Builder b{m, std::vector<std::array<double, 3>>(m.triangle_count())};
  for (const std::uint32_t t : m.bvh_triangles)
    for (int c = 0; c < 3; ++c) {
      double sum = 0.0;
      for (const std::uint32_t v : m.triangles[t]) sum += m.rest_position_m[3 * v + static_cast<std::size_t>(c)];
      b.centroid[t][static_cast<std::size_t>(c)] = sum / 3.0;
    }
  b.build(0, static_cast<std::uint32_t>(m.bvh_triangles.size()));
  // Which subtrees hold cavity-wall triangles (pathology contact looks for nothing else).
  m.bvh_has_wall.assign(m.bvh.size(), 0);
  for (std::size_t i = m.bvh.size(); i-- > 0;) {
    const BvhNode& node = m.bvh[i];
    if (node.count > 0) {
      for (std::uint32_t k = node.first; k < node.first + node.count; ++k)
        if (m.triangle_group[m.bvh_triangles[k]] == 0) m.bvh_has_wall[i] = 1;
    } else {
      m.bvh_has_wall[i] = (m.bvh_has_wall[node.first] || m.bvh_has_wall[node.right]) ? 1 : 0;
    }
  }
}

void refit_bvh(const Model& m, const float* x, float margin, std::span<Box> boxes) {
  // Preorder puts children after their parent, so a reverse sweep refits bottom-up.
  for (std::size_t i = m.bvh.size(); i-- > 0;) {
    const BvhNode& node = m.bvh[i];
    Box box{{1e30f, 1e30f, 1e30f}, {-1e30f, -1e30f, -1e30f}};
    if (node.count > 0) {
      for (std::uint32_t k = node.first; k < node.first + node.count; ++k)
        for (const std::uint32_t v : m.triangles[m.bvh_triangles[k]])
          for (int c = 0; c < 3; ++c) {
            box.lo[c] = std::min(box.lo[c], x[4 * v + static_cast<std::size_t>(c)]);
            box.hi[c] = std::max(box.hi[c], x[4 * v + static_cast<std::size_t>(c)]);
          }
      for (int c = 0; c < 3; ++c) {
        box.lo[c] -= margin;
        box.hi[c] += margin;
      }
    } else {
      const Box& l = boxes[node.first];
      const Box& r = boxes[node.right];
      for (int c = 0; c < 3; ++c) {
        box.lo[c] = std::min(l.lo[c], r.lo[c]);
        box.hi[c] = std::max(l.hi[c], r.hi[c]);
      }
    }
    boxes[i] = box;
  }
}

std::size_t query_bvh(const Model& m, std::span<const Box> boxes, const Box& q, std::span<std::uint32_t> out,
                      bool wall_only) {
  if (m.bvh.empty()) return 0;
  std::uint32_t stack[64];
  std::size_t top = 0, found = 0;
  stack[top++] = 0;
  while (top > 0) {
    const std::uint32_t i = stack[--top];
    const Box& b = boxes[i];
    bool overlap = true;
    for (int c = 0; c < 3; ++c) overlap = overlap && b.lo[c] <= q.hi[c] && q.lo[c] <= b.hi[c];
    if (!overlap || (wall_only && !m.bvh_has_wall[i])) continue;
    const BvhNode& node = m.bvh[i];
    if (node.count > 0) {
      for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
        if (found < out.size()) out[found] = m.bvh_triangles[k];
        ++found;
      }
    } else if (top + 2 <= 64) {  // depth is log2(t/4) + 1 for median splits, far below 64
      stack[top++] = node.right;
      stack[top++] = node.first;
    }
  }
  return found;
}

}  // namespace hysim::physics
