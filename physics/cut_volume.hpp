// Tissue a cut can remove: a dense voxel grid over one pathology and the wall under it, in a frame
// of its own (origin, three unit axes, cubic cells), each cell fluid, pathology or wall, and removed
// once a loop electrode has swept it. Built at load from the closed scene surface (which cells are
// tissue) and a classifier (which tissue cells are the pathology); cut in the tick, allocation-free.
// docs/resection.md says why a dense grid (and not a level set or a tetrahedral model).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "base/expected.hpp"

namespace hysim::physics {

using Vec3 = Eigen::Vector3d;

enum class CutTissue : std::uint8_t { fluid = 0, pathology = 1, wall = 2 };
inline constexpr std::uint8_t kCutTissueMask = 0x03;
inline constexpr std::uint8_t kCutRemoved = 0x80;  //!< set on a tissue cell once cut away

//! Largest grid a pathology may take (cells); a larger request is refused when it is built.
inline constexpr std::size_t kMaxCutCells = 8u << 20;

struct CutGridSpec {
  Vec3 origin_m = Vec3::Zero();                        //!< world position of the grid frame's origin [m]
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  //!< columns: the frame's unit x, y, z in world
  Vec3 min_local_m = Vec3::Zero();                     //!< [m] lower corner of the box, in the frame
  Vec3 max_local_m = Vec3::Zero();                     //!< [m] upper corner
  double cell_m = 0.5e-3;                              //!< cubic cell edge [m], (0, 5 mm]
};

//! Shape: nx·ny·nz cells, x fastest; cell (i, j, k) is centred at min_local + (i+½, j+½, k+½)·cell.
struct CutGrid {
  CutGridSpec spec;
  int nx = 0, ny = 0, nz = 0;
  std::vector<std::uint8_t> cell;              //!< CutTissue | kCutRemoved, nx·ny·nz
  std::vector<std::uint32_t> layer_pathology;  //!< per k: pathology cells not removed, nz
  std::vector<float> serosa_local_z_m;  //!< per column (i, j): frame z of the wall's far side [m], nx·ny (NaN: none)
  std::uint32_t pathology_cells = 0;    //!< pathology cells at load
  int base_layer = 0;                   //!< lowest layer holding pathology at load
  std::uint32_t removed_pathology = 0;  //!< pathology cells removed so far
  std::uint32_t removed_wall = 0;       //!< wall cells removed so far
  std::uint64_t removed_hash = 0;       //!< sum of cell_mix(index) over the removed cells: which ones, order-free

  //! Marks a solid cell of layer k removed and keeps the counts and removed_hash.
  void remove(std::size_t c, int k) {
    if (tissue(c) == CutTissue::pathology) {
      ++removed_pathology;
      --layer_pathology[static_cast<std::size_t>(k)];
    } else {
      ++removed_wall;
    }
    cell[c] = static_cast<std::uint8_t>(cell[c] | kCutRemoved);
    removed_hash += cell_mix(c);
  }
  //! A cell index mixed to 64 well-spread bits (the splitmix64 finaliser).
  static std::uint64_t cell_mix(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
  }

  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(nx) *
               (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny) * static_cast<std::size_t>(k));
  }
  double cell_volume_m3() const { return spec.cell_m * spec.cell_m * spec.cell_m; }
  Vec3 local_centre(int i, int j, int k) const {
    return spec.min_local_m + spec.cell_m * Vec3(i + 0.5, j + 0.5, k + 0.5);
  }
  Vec3 to_local(const Vec3& world_m) const { return spec.axes.transpose() * (world_m - spec.origin_m); }
  Vec3 to_world(const Vec3& local_m) const { return spec.origin_m + spec.axes * local_m; }
  CutTissue tissue(std::size_t c) const { return static_cast<CutTissue>(cell[c] & kCutTissueMask); }
  bool solid(std::size_t c) const { return (cell[c] & kCutTissueMask) != 0 && (cell[c] & kCutRemoved) == 0; }
  //! The cell holding a frame point, if inside the box.
  std::optional<std::array<int, 3>> cell_of(const Vec3& local_m) const;
};

//! Which tissue a tissue cell (inside the closed surface) is, by its world centre.
using CutClassifier = std::function<CutTissue(const Vec3& world_m)>;

//! Builds the grid: a cell is tissue when its centre is inside the closed, consistently oriented
//! surface (vertices [m], triangles), found by the parity of a line along the frame's z through each
//! column; the classifier then names each tissue cell pathology or wall. Refused (bad_input) when
//! the box is empty, the cell size out of range or the grid larger than kMaxCutCells.
Expected<CutGrid> build_cut_grid(const CutGridSpec& spec, std::span<const Vec3> vertices_m,
                                 std::span<const std::array<std::uint32_t, 3>> triangles,
                                 const CutClassifier& classify);

//! The loop electrode at one instant: a half disc of wire (radius r) in the plane normal to the
//! shaft, on the side `down` of its centre, of thickness 2·wire.
struct LoopPose {
  Vec3 centre_m = Vec3::Zero();
  Vec3 normal{0, 0, 1};  //!< unit, the shaft direction (the disc's plane normal)
  Vec3 down{0, -1, 0};   //!< unit, in the plane: the side the wire arc is on
  double radius_m = 2.2e-3;
  double wire_m = 0.18e-3;  //!< wire radius [m]
};

//! What one sweep removed.
struct CutSweep {
  std::uint32_t pathology = 0;                     //!< pathology cells removed
  std::uint32_t wall = 0;                          //!< wall cells removed
  Vec3 centroid_sum_local_m = Vec3::Zero();        //!< sum of the removed cells' frame centres [m]
  double min_serosa_distance_m = 1e30;             //!< least distance of a removed wall cell to the serosa along z [m]
  std::array<int, 3> lo{0, 0, 0}, hi{-1, -1, -1};  //!< cell box of the removed cells (hi < lo: none)
  std::uint32_t total() const { return pathology + wall; }
};

//! Which tissue a sweep may remove.
enum class CutTarget : std::uint8_t { pathology_only, wall_only, all };

//! Removes every cell whose centre the half disc passes over between two poses given in the grid's
//! frame (the motion is split into steps of at most one wire radius, up to kMaxSweepSteps; a faster
//! motion leaves gaps and the count of such sweeps is the caller's to report). Allocation-free.
CutSweep sweep_loop(CutGrid& grid, const LoopPose& from_local, const LoopPose& to_local, CutTarget target);
inline constexpr int kMaxSweepSteps = 64;

//! What lies under the loop at one pose (grid frame), read only: solid cells by tissue, the lowest
//! frame z the disc reaches, and the least serosa distance of a solid wall cell in it.
struct LoopCount {
  std::uint32_t pathology = 0;
  std::uint32_t wall = 0;
  double min_z_m = 1e30;
  double min_serosa_distance_m = 1e30;
};
LoopCount count_under_loop(const CutGrid& grid, const LoopPose& pose_local);

//! The frame centre of the nearest solid (tissue, not removed) cell within max_cells of a frame
//! point, searched in growing cubic shells; empty when there is none.
std::optional<Vec3> nearest_solid(const CutGrid& grid, const Vec3& local_m, int max_cells);

//! A layer with no pathology cell left and pathology above it: what is above is cut off. Returns
//! the lowest such layer at or above from_k (the attachment's layer, e.g. base_layer), or -1.
int severed_layer(const CutGrid& grid, int from_k);

}  // namespace hysim::physics
