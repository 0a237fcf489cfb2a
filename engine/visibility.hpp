// What the scope sees: which cavity triangles and landmarks are inside the view cone, facing the
// scope, within range and not hidden behind other tissue (ray cast through a uniform grid built
// once at session load). Feeds the "surface seen" and "targets seen" metrics.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace hysim::engine {

struct ViewCone {
  Eigen::Vector3d tip_m{0, 0, 0};  //!< scope tip [m]
  Eigen::Vector3d dir{0, 0, 1};    //!< unit view direction
  double half_fov_rad = 0.87;      //!< half field of view [rad] (~100 deg full)
  double max_range_m = 0.05;       //!< beyond this the headlight is too dim to inspect [m]
};

class VisibilityMap {
 public:
  //! positions_m: 3 per vertex; triangles: 3 indices each; counted: which triangles belong to the
  //! surface whose coverage is measured (cavity). The grid is sized from these rest positions.
  VisibilityMap(std::span<const double> positions_m, std::span<const std::uint32_t> triangles,
                std::span<const std::uint8_t> counted);

  //! Marks the counted triangles visible from the cone; positions may have deformed slightly.
  void observe(const ViewCone& cone, std::span<const double> positions_m);
  //! True when point p [m] is inside the cone and no triangle hides it.
  bool point_visible(const ViewCone& cone, const Eigen::Vector3d& p, std::span<const double> positions_m) const;

  //! Area-weighted fraction of counted triangles seen so far, [0, 1].
  double seen_fraction() const;
  const std::vector<std::uint8_t>& seen() const { return seen_; }

 private:
  bool occluded(const Eigen::Vector3d& from, const Eigen::Vector3d& to, std::uint32_t ignore,
                std::span<const double> positions_m) const;
  Eigen::Vector3d vertex(std::span<const double> p, std::uint32_t i) const {
    return {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
  }

  std::vector<std::uint32_t> tri_;
  std::vector<std::uint8_t> counted_;
  std::vector<std::uint8_t> seen_;
  std::vector<double> area_;
  double counted_area_ = 0.0;
  // Uniform grid: cell -> triangle list (CSR).
  Eigen::Vector3d origin_{0, 0, 0};
  double cell_m_ = 1.0;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_tris_;
};

}  // namespace hysim::engine
