// Nonlinear Gauss-Seidel spring relaxation (see relax.hpp).
#include "physics/relax.hpp"

#include <algorithm>
#include <cmath>

namespace hysim::physics {

double max_free_force(const SpringNetwork& net) {
  std::vector<Vec3> force(net.position_m.size(), Vec3::Zero());
  for (const auto& s : net.springs) {
    const Vec3 d = net.position_m[s.b] - net.position_m[s.a];
    const double len = d.norm();
    const Vec3 f = len > 0 ? Vec3(s.k_n_per_m * (len - s.rest_m) * d / len) : Vec3::Zero();
    force[s.a] += f;
    force[s.b] -= f;
  }
  double worst = 0.0;
  for (std::size_t i = 0; i < force.size(); ++i)
    if (!net.fixed[i]) worst = std::max(worst, force[i].norm());
  return worst;
}

RelaxResult relax(SpringNetwork& net, int max_iterations, double tolerance_m, const std::function<bool()>& abandon,
                  int check_every) {
  const std::size_t n = net.position_m.size();
  // Adjacency (CSR): for each node its springs' other ends, rest lengths and stiffnesses.
  std::vector<std::uint32_t> start(n + 1, 0);
  for (const auto& s : net.springs) ++start[s.a + 1], ++start[s.b + 1];
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  struct Link {
    std::uint32_t other;
    double rest, k;
  };
  std::vector<Link> links(start[n]);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (const auto& s : net.springs) {
      links[fill[s.a]++] = {s.b, s.rest_m, s.k_n_per_m};
      links[fill[s.b]++] = {s.a, s.rest_m, s.k_n_per_m};
    }
  }
  std::vector<std::uint32_t> free_nodes;
  for (std::uint32_t i = 0; i < n; ++i)
    if (!net.fixed[i] && start[i + 1] > start[i]) free_nodes.push_back(i);
  RelaxResult result;
  auto& x = net.position_m;
  for (int it = 0; it < max_iterations; ++it) {
    double largest = 0.0;
    for (auto i : free_nodes) {
      Vec3 sum = Vec3::Zero();
      double ksum = 0.0;
      for (std::uint32_t l = start[i]; l < start[i + 1]; ++l) {
        const Link& link = links[l];
        const Vec3 d = x[i] - x[link.other];
        const double len = d.norm();
        const Vec3 target = len > 1e-15 ? Vec3(x[link.other] + link.rest * d / len) : x[link.other];
        sum += link.k * target;
        ksum += link.k;
      }
      const Vec3 next = sum / ksum;
      largest = std::max(largest, (next - x[i]).norm());
      x[i] = next;
    }
    result.iterations = it + 1;
    result.last_step_m = largest;
    if (largest < tolerance_m) break;
    if (abandon && check_every > 0 && result.iterations % check_every == 0 && abandon()) {
      result.abandoned = true;
      break;
    }
  }
  if (abandon && !result.abandoned && abandon()) result.abandoned = true;
  result.residual_n = max_free_force(net);
  return result;
}

}  // namespace hysim::physics
