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

//! How one requested pathology became what was built. A given (fixed) pathology is built as given or
//! the scene is refused; a drawn one may be shrunk after failed places, and a drawn sibling polyp
//! may be dropped: both are recorded here so that every report can state them.
struct PathologyOutcome {
  bool drawn = false;                //!< type and size drawn from the seed
  PathologyParams requested;         //!< as given, or as first drawn
  std::optional<std::size_t> built;  //!< index into Scene::pathologies; empty: dropped
  int attempts = 0;                  //!< placement tries (1: the first place held it)
  int shrinks = 0;                   //!< times the drawn size was scaled by kShrinkFactor
  std::string first_failure;         //!< why the first try failed (empty if it did not)
};

//! A drawn pathology that failed three places is scaled by this (its every size) before the next.
inline constexpr double kShrinkFactor = 0.75;

struct Scene {
  Organ organ;                                //!< the healthy organ before fusion
  TriangleMesh mesh;                          //!< fused, closed, outward; tissue label per vertex
  std::vector<Region> region;                 //!< per vertex of mesh
  std::vector<FusedPathology> pathologies;    //!< indices refer to mesh
  physics::Model model;                       //!< nodes: mesh vertices, then skeleton nodes
  std::vector<std::uint32_t> skeleton_first;  //!< first model node of each pathology's skeleton
  FusionStages stages;                        //!< when requested: the first pathology's Figure 2
  std::vector<PathologyOutcome> outcomes;     //!< one per requested pathology, in request order
  SceneTimings timings;
};

//! One line for every change between request and scene (a drawn pathology shrunk or dropped), e.g.
//! "pathology 1: the drawn myoma of 24.0 mm was shrunk to 18.0 mm to fit (first try: ...)"; empty
//! when everything was built as requested.
std::vector<std::string> outcome_notes(const Scene& scene);

//! The pathology's main size as the flags name it: "diameter 24.0 mm" or "length 12.0 mm".
std::string size_text(const PathologyParams& params);

//! Builds the scene. An error names why; its kind tells an invalid request (bad_input), a valid one
//! that this seed's organ and places cannot hold (does_not_fit: another draw may) and a failure of
//! the program (internal).
struct SceneResult {
  std::optional<Scene> scene;
  std::optional<Error> error;
};

SceneResult build_scene(const SceneRequest& request);

//! The seed's pathology: type, size and shape with clinical weights (FIGO 0:1:2 = 86:298:81,
//! Lasmar 2011; polyps mostly small, half pedunculated), sized to the organ's cavity.
PathologyParams random_pathology_params(base::Rng& rng, const Organ& organ);

//! Clinical region weights for placement (polyps mostly fundal and cornual; paper section 2.2).
Region random_region(base::Rng& rng, PathologyType type);

}  // namespace hysim::pathology
