// Where to press a fused pathology to feel it: a point of its surface with room for the tool in
// front of it, so a probe measures the pathology and not a tool wedged against the opposite wall.
#pragma once

#include <optional>

#include "engine/simulation.hpp"

namespace hysim::engine {

struct ProbeSite {
  Vec3 point_m{0, 0, 0};        //!< a vertex of the pathology's surface [m]
  Vec3 outward{0, 0, 0};        //!< unit surface normal there, into the cavity
  double room_m = 0.0;          //!< free distance along `outward` to the next surface [m]
  double axis_angle_deg = 0.0;  //!< angle between `outward` and the pathology's axis [deg]
};

//! The probe site on the pathology of `target` (a pathology target of the scene), among the
//! vertices labelled `tissue` in its outer half (at most half its height below the tip): the one
//! nearest to the axis direction among those with at least `wanted_room_m` in front of them, or
//! the roomiest when none has that much. nullopt when the target has no axis or no such vertex.
std::optional<ProbeSite> probe_site(const SessionScene& scene, const SceneTarget& target, pathology::Tissue tissue,
                                    double wanted_room_m);

}  // namespace hysim::engine
