// From a resolved case (scenarios::Session) to the scene a session simulates: the organ with its
// parameters, the pathologies fused in (pathology::build_scene), the targets to find, and the
// scope's fulcrum at the external os.
#pragma once

#include <optional>
#include <string>

#include "engine/simulation.hpp"
#include "physics/expected.hpp"
#include "scenarios/resolve.hpp"

namespace hysim::engine {

struct SceneSetupError {
  std::string message;
  bool bad_input = true;  //!< the case is impossible (exit 2), not an internal failure (exit 1)
};

struct SceneSetup {
  std::optional<SessionScene> scene;
  std::optional<SceneSetupError> error;
};

//! Builds the scene; the physics model is stepped at the options' tick with their coupling.
SceneSetup build_session_scene(const scenarios::Session& session, const SimulationOptions& options);

//! The session's physics model: the scene's nodes and springs, plus every cavity-facing triangle
//! (cavity lining and pathology surfaces) colliding with the tool, the lining alone loaded by the
//! distension pressure, in physics' orientation (normal from the fluid into the tissue: the mesh's reversed);
//! surface group 0 for the lining, 1 + k for the k-th pathology (pathology-vs-cavity contact).
Expected<physics::Model> session_model(const pathology::TriangleMesh& mesh, const physics::Model& scene_model,
                                       const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pathology_vertices,
                                       const SimulationOptions& options);

}  // namespace hysim::engine
