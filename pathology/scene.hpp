// The whole pipeline of `hysim scene`: organ -> pathologies (designed or drawn from the seed) ->
// placement -> fusion -> one closed scene mesh with tissue labels and regions, and the combined
// physics::Model for the simulation.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pathology/designer.hpp"
#include "pathology/fusion.hpp"
#include "pathology/uterus.hpp"
#include "physics/model.hpp"

namespace hysim::pathology {

//! One requested pathology: given parameters or drawn from the seed, at a region or anywhere.
struct PathologyRequest {
  std::optional<PathologyParams> params;  //!< empty: type and parameters from the seed
  std::optional<Region> region;           //!< empty: drawn with clinical weights
};

struct SceneRequest {
  std::uint64_t seed = 1;
  std::optional<OrganParams> organ_params;  //!< empty: drawn from the seed inside the ranges
  std::optional<Organ> organ;               //!< a prepared organ (e.g. load_organ) instead
  //! The pathologies; empty: the seed decides (one, with about 20 % multiple polyps).
  std::vector<PathologyRequest> pathologies;
  std::optional<std::uint32_t> count;  //!< --pathologies N: total count (missing ones drawn)
  std::optional<Region> location;      //!< --location: region for every pathology that has none
  bool keep_stages = false;            //!< copy the Figure 2 stage meshes
  bool verify = true;                  //!< final closed-manifold and self-intersection check
};

//! Wall-clock of the stages [ms].
struct SceneTimings {
  double organ_ms = 0, design_ms = 0, fusion_ms = 0, model_ms = 0, verify_ms = 0;
  double total_ms() const { return organ_ms + design_ms + fusion_ms + model_ms + verify_ms; }
};

struct Scene {
  Organ organ;                                //!< the healthy organ before fusion
  TriangleMesh mesh;                          //!< fused, closed, outward; tissue label per vertex
  std::vector<Region> region;                 //!< per vertex of mesh
  std::vector<FusedPathology> pathologies;    //!< indices refer to mesh
  physics::Model model;                       //!< nodes: mesh vertices, then skeleton nodes
  std::vector<std::uint32_t> skeleton_first;  //!< first model node of each pathology's skeleton
  FusionStages stages;                        //!< when requested: the first pathology's Figure 2
  SceneTimings timings;
};

//! Builds the scene. Errors of the input (impossible cases) start with "invalid:"-free text naming
//! why; `bad_input` tells them from internal failures.
struct SceneError {
  std::string message;
  bool bad_input = true;
};

struct SceneResult {
  std::optional<Scene> scene;
  std::optional<SceneError> error;
};

SceneResult build_scene(const SceneRequest& request);

//! The seed's pathology: type, size and shape with clinical weights (FIGO 0:1:2 = 86:298:81,
//! Lasmar 2011; polyps mostly small, half pedunculated), sized to the organ's cavity.
PathologyParams random_pathology_params(Rng& rng, const Organ& organ);

//! Clinical region weights for placement (polyps mostly fundal and cornual; paper section 2.2).
Region random_region(Rng& rng, PathologyType type);

}  // namespace hysim::pathology
