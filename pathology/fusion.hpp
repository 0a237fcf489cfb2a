// Paper section 4: fusion of a designed pathology into the organ's cavity surface. Transform T to
// the origin point, local refinement to the rim's resolution, the hole with rim R_organ, the
// dynamic-programming rim strip, zero-rest-length springs relaxed, collisions per Table 1.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "base/expected.hpp"
#include "pathology/designer.hpp"
#include "pathology/mesh.hpp"
#include "pathology/uterus.hpp"

namespace hysim::pathology {

//! The scene mesh while pathologies are fused in, with per-vertex annotations. Vertices of holes
//! stay in the arrays (unreferenced) until compact() drops them.
struct WorkMesh {
  TriangleMesh mesh;                       //!< tissue labels on every vertex
  std::vector<Region> region;              //!< per vertex
  std::vector<std::uint8_t> cavity;        //!< 1: organ cavity-surface vertex
  std::vector<std::uint8_t> locked;        //!< 1: pathology vertex or rim of an earlier fusion
  std::vector<std::int32_t> wall_partner;  //!< cavity vertex -> anchoring outer vertex, else -1
  double wall_thickness_m = 0.012;         //!< [m] nominal wall, bounds collision corrections
  Vec3 axis = Vec3::UnitZ();               //!< the organ's axis (external os -> fundus): a bent polyp leans down it

  static WorkMesh from_organ(const Organ& organ);
  std::uint32_t add_vertex(const Vec3& x, Tissue tissue, Region region, bool cavity, bool locked);
};

//! Where a pathology goes: a point on the cavity surface and the inward (into the cavity) normal.
struct Placement {
  std::uint32_t vertex = 0;  //!< origin vertex of the work mesh
  Vec3 origin_m;             //!< [m] p
  Vec3 normal;               //!< unit, into the cavity: the pathology's +z
  Vec3 reference;            //!< unit, tangent: the pathology's +x (its first width)
  Region region = Region::fundus;
  //! A polyp too tall for the free depth here is bent along the cavity instead of refused.
  bool bend_if_needed = false;
};

//! A spring of the fused scene. Node indices: mesh vertices, then skeleton nodes at
//! skeleton_base + k (skeleton_base = vertex count, fixed when the scene is compacted).
struct SceneSpring {
  std::uint32_t a = 0, b = 0;
  double rest_m = 0.0;       //!< [m]
  double k_n_per_m = 0.0;    //!< [N/m]
  double c_n_s_per_m = 0.0;  //!< [N s/m]
  physics::SpringKind kind = physics::SpringKind::surface;
  physics::Material material = physics::Material::endometrium;
};

//! What one fusion produced.
struct FusedPathology {
  PathologyType type = PathologyType::myoma;
  PathologyParams params;
  Region region = Region::fundus;
  Vec3 origin_m;                   //!< [m] p on the original cavity surface
  Vec3 axis;                       //!< unit axis (into the cavity)
  double socket_depth_m = 0.0;     //!< [m] Sigma below p along the axis (negative: above)
  double height_m = 0.0;           //!< [m] designed height above Sigma
  std::uint32_t first_vertex = 0;  //!< its surface vertices are [first, first + count)
  std::uint32_t vertex_count = 0;
  std::vector<std::uint32_t> organ_rim;             //!< R_organ, work-mesh vertex ids, CCW about the axis
  std::vector<std::uint32_t> pathology_rim;         //!< R_pathology, work-mesh vertex ids, CCW
  std::vector<std::array<std::uint32_t, 3>> strip;  //!< the m + n rim triangles (work-mesh ids)
  std::vector<Vec3> skeleton_m;                     //!< [m] skeleton nodes after relaxation
  //! Pathology springs (designer's) with skeleton nodes numbered 0x80000000 | k, and the fusion
  //! springs (zero rest length) between organ rim and pathology rim vertices.
  std::vector<SceneSpring> springs;
  int relax_iterations = 0;               //!< fusion relaxation sweeps
  double relax_residual_n = 0.0;          //!< [N] largest net force on a free node afterwards
  double relax_diagnostic_force_n = 0.0;  //!< [N] same, right after the fusion relaxation
  double fusion_stiffness_n_per_m = 0.0;  //!< [N/m] k of the zero-length springs
  //! Myoma: the pull on the lining relative to its edge springs (1, halved if it would fold the
  //! strip or the lining; 0: no pull); polyps: unused (their own springs relax).
  double lining_pull = 0.0;
  //! Myoma: how the organ gave way (pathology/room.hpp) [m]: the wall in front pushed (or the base
  //! moved back), the side walls widened, the base area's height over its plane before flattening.
  double room_pushed_m = 0.0;
  double room_widened_m = 0.0;
  double room_flattened_m = 0.0;
  std::size_t collision_corrected = 0;  //!< points moved by collision handling
  double collision_max_move_m = 0.0;    //!< [m] largest such move
  double hole_semi_axes_m[2] = {0, 0};  //!< [m] removed region, an ellipse on the tangent plane
  bool bent = false;                    //!< a polyp too tall for the depth in front of its wall, bent along the cavity
  //! [ms] refine, cut, strip (projection + DP + merge), relax, collisions.
  std::array<double, 5> timings_ms = {0, 0, 0, 0, 0};
};

inline constexpr std::uint32_t kSkeletonNode = 0x80000000u;

//! Optional copies of the paper's Figure 2 stages.
struct FusionStages {
  TriangleMesh before_merge;      //!< organ with the hole and the placed pathology, unconnected
  TriangleMesh rim_connections;   //!< plus the strip, before relaxation
  TriangleMesh after_relaxation;  //!< after relaxation and collision handling
};

//! Fuses one pathology at the placement. With `bend_if_needed`, a polyp too tall for the free depth
//! in front of its wall is bent along the cavity first (pathology/polyp_bend.hpp). Errors (impossible cases, the fault
//! of the input) name the pathology's size, the region and why: base too large for the local
//! surface, overlap with an earlier pathology or the outer wall, a myoma's height beyond the free
//! cavity depth, a polyp's length beyond the free path along the cavity, a collision that would
//! push the wall more than half its thickness.
Expected<FusedPathology> fuse_pathology(WorkMesh& work, const Pathology& pathology, const Placement& placement,
                                        FusionStages* stages);

//! Free distance [m] from p along the normal to the next surface of the work mesh (infinity if
//! none), ignoring the triangles `skip` marks (a hole being cut).
double free_depth(const WorkMesh& work, const Placement& placement, const std::vector<std::uint8_t>* skip = nullptr);

//! Drops unreferenced vertices; returns old -> new index (-1 for dropped) and renumbers `fused`.
std::vector<std::int64_t> compact(WorkMesh& work, std::vector<FusedPathology>& fused);

}  // namespace hysim::pathology
