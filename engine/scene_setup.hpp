// From a resolved case (scenarios::Session) to the scene a session simulates: the organ with its
// parameters, the pathologies fused in (pathology::build_scene), the targets to find, and the
// scope's fulcrum at the external os.
#pragma once

#include <array>

#include <optional>
#include <string>

#include "base/expected.hpp"
#include "engine/simulation.hpp"
#include "pathology/scene.hpp"
#include "scenarios/resolve.hpp"

namespace hysim::engine {

struct SceneSetup {
  std::optional<SessionScene> scene;
  //! bad_input or does_not_fit: the case or this draw of it is impossible (exit 2); internal (exit 1)
  std::optional<Error> error;
};

//! What pathology::build_scene is asked for a session: its organ, its pathologies at their regions,
//! the scene's and each pathology's seed derived from the session seed (the editor builds the same).
Expected<pathology::SceneRequest> session_scene_request(const scenarios::Session& session);

//! The session's scope in its built scene: fulcrum at the external os, entering along the organ's
//! axis, the tip starting just past the internal os.
ScopeConfig session_scope(const pathology::TriangleMesh& mesh, const pathology::Organ& organ,
                          const scenarios::Session& session);

//! Builds the scene; the physics model is stepped at the options' tick with their coupling.
SceneSetup build_session_scene(const scenarios::Session& session, const SimulationOptions& options);

//! Draws of a case tried before giving up on it (each a fresh, seeded draw of its ranges).
inline constexpr int kDrawAttempts = 16;

struct DrawnScene {
  scenarios::Session session;  //!< the draw that was built (or the last one tried)
  SceneSetup setup;            //!< scene, or the error of the last attempt
  int redraws = 0;             //!< draws after the first
  std::string first_error;     //!< why the first draw could not be built (empty if it could)
};

//! Resolves the case with `seed` and builds its scene. The case's ranges are drawn independently of
//! the organ drawn with them, so a draw can be impossible (a myoma taller than the cavity there);
//! such a draw is redrawn from derive_seed(seed, "redraw/k"). The same seed always gives the same
//! attempts, so replays rebuild the same patient. A case with fixed pathology values still gets a
//! new organ and surface perturbation per draw; an impossible case fails with the first reason.
//! Every error but an internal one is redrawn: a draw of the case's ranges can be inconsistent
//! (bad input, e.g. an organ) as well as too large for its organ (does not fit).
DrawnScene draw_session_scene(const scenarios::CaseSpec& spec, std::uint64_t seed, const SimulationOptions& options);

//! A pathology's surface in the scene mesh: vertices [first, first + count), laid out as the
//! designer lays them (ring * ring_points + i, ring 0 on the socket, the tip last).
struct PathologySurface {
  std::uint32_t first = 0;
  std::uint32_t count = 0;
  std::uint32_t ring_points = 0;  //!< points per ring; 0: unknown layout (collides at full resolution)
};

//! A coarse collision surface over a designer-layout pathology: every second ring (and the last)
//! and every second point, closed to the tip, oriented like the fine surface. A patch whose coarse
//! face turns more than 60 degrees from the fine surface it covers (a sharp neck, a flared base) is
//! left out, and its fine triangles keep colliding (`fine_vertex`). The pathology meshes are 3-5x
//! finer than the lining; the coarse surface stays within about 0.2 mm of the fine one (tested),
//! far below what the 1.5 mm scope tip resolves, and the tool meets a quarter of the triangles.
struct CoarseCollision {
  std::vector<std::array<std::uint32_t, 3>> triangles;  //!< coarse triangles, mesh vertex ids
  //! per surface vertex (count entries): 1 where fine triangles keep colliding; empty: no coarse
  //! surface at all (odd ring size, fewer than 4 rings), the pathology collides at full resolution
  std::vector<std::uint8_t> fine_vertex;
};
CoarseCollision coarse_collision_surface(const pathology::TriangleMesh& mesh, const PathologySurface& surface);

//! The session's physics model: the scene's nodes and springs, plus every cavity-facing triangle
//! colliding with the tool (the lining, and each pathology through its coarse collision surface),
//! the lining alone loaded by the distension pressure, in physics' orientation (normal from the
//! fluid into the tissue: the mesh's reversed); surface group 0 for the lining, 1 + k for the k-th
//! pathology (pathology-vs-cavity contact). `canal` (per mesh vertex, may be empty) marks the
//! cervical canal, whose triangles hold the sheath and are left out of the tool's contact.
Expected<physics::Model> session_model(const pathology::TriangleMesh& mesh, const physics::Model& scene_model,
                                       const std::vector<PathologySurface>& pathologies,
                                       const SimulationOptions& options, const std::vector<std::uint8_t>& canal = {});

}  // namespace hysim::engine
