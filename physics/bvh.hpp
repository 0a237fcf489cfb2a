// Bounding-volume hierarchy over the collision triangles: topology built once from the rest shape
// (Model::bvh), boxes refitted bottom-up from the current positions once a node leaves their margin
// (StepWork::bvh_boxes).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "physics/model.hpp"

namespace hysim::physics {

//! Axis-aligned box [m], float: lo xyz, hi xyz.
struct Box {
  float lo[3];
  float hi[3];
};

//! Builds Model::bvh and Model::bvh_triangles by median splits of triangle centroids (<= 4 per leaf).
void build_bvh(Model& model);

//! Refits all boxes (size bvh.size()) from node positions x (4 floats per node), grown by margin [m].
void refit_bvh(const Model& model, const float* x, float margin_m, std::span<Box> boxes);

//! Writes the collision triangles whose box overlaps `query` to out (up to its size); returns the
//! number found, which may exceed out.size() (then the rest were dropped). Allocates nothing.
//! With wall_only, subtrees without a cavity-wall (group 0) triangle are skipped.
std::size_t query_bvh(const Model& model, std::span<const Box> boxes, const Box& query, std::span<std::uint32_t> out,
                      bool wall_only = false);

}  // namespace hysim::physics
