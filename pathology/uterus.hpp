// The healthy organ: a parametric uterus with a distended cavity (fundus, cornua with the tubal
// ostia, anterior/posterior and lateral walls, isthmus, cervical canal) and its outer wall, joined
// at the external os into one closed, outward-oriented triangle mesh; or an organ read from a file.
//
// Organ frame (RAS, metres): origin at the centre of the external os; before the version rotation
// +z runs along the uterine axis from the external os to the fundus, +x to the patient's right,
// +y anterior. The version angle then tilts the uterus about the x axis (anteversion: the fundus
// towards +y). The scene's +z before rotation is the axis along which the hysteroscope enters.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"
#include "base/random.hpp"
#include "pathology/mesh.hpp"

namespace hysim::pathology {

//! Named surface regions of the organ (every vertex has one).
enum class Region : std::uint8_t {
  fundus,
  left_cornu,
  right_cornu,
  anterior,
  posterior,
  left_wall,
  right_wall,
  isthmus,
  cervical_canal,
};
inline constexpr std::size_t kRegionCount = 9;
//! "fundus", "left-cornu", ... as case files and the CLI spell them.
const char* to_string(Region region);
//! Parses a region name; the error lists the valid names.
Expected<Region> region_from_string(std::string_view name);

//! Anatomical parameters, SI inside. Names, ranges and sources: organ_param_table().
struct OrganParams {
  double cavity_length_m = 0.035;            //!< internal os to fundal midline [m]
  double fundal_width_m = 0.028;             //!< between the tubal ostia [m]
  double cornual_depth_m = 0.005;            //!< ostium above the fundal midline [m]
  double ap_depth_m = 0.010;                 //!< antero-posterior cavity depth at distension [m]
  double cervical_canal_length_m = 0.030;    //!< external to internal os [m]
  double cervical_canal_diameter_m = 0.006;  //!< widest canal diameter at distension [m]
  double wall_thickness_m = 0.012;           //!< myometrium, lateral and antero-posterior [m]
  double version_angle_deg = 20.0;           //!< anteversion > 0, retroversion < 0 [deg]
  //! Mesh resolution: vertices per ring around the cavity axis, [16, 512].
  std::uint32_t points_per_ring = 64;
};

//! One row of the parameter table, in user units (mm or deg).
struct OrganParamInfo {
  const char* name;            //!< exact case-file / CLI name, e.g. "cavity_length"
  double min;                  //!< smallest allowed value [unit]
  double max;                  //!< largest allowed value [unit]
  double default_value;        //!< default [unit]
  const char* unit;            //!< "mm" or "deg"
  const char* source;          //!< where the range comes from
  double OrganParams::*field;  //!< the SI field it sets
  double to_si;                //!< factor from unit to SI (1e-3 for mm, 1 for deg)
};

//! The eight anatomical parameters with clinical ranges, defaults and sources.
std::span<const OrganParamInfo> organ_param_table();
//! The row of a parameter by name, or nullptr.
const OrganParamInfo* find_organ_param(std::string_view name);
//! Sets one parameter given in user units; the error names it, the value and the range.
Status set_organ_param(OrganParams& params, std::string_view name, double value_in_unit);
//! Value of one parameter in user units.
double organ_param_value(const OrganParams& params, const OrganParamInfo& info);

//! Ranges, finiteness and consistency (e.g. the cornual recess must be shallower than the cavity).
Status validate(const OrganParams& params);

//! Parameters drawn from the seed inside their ranges: a truncated normal around the default
//! (sd = range / 6) for the lengths, anteversion with probability 0.8 (clinical-facts.md).
OrganParams random_organ_params(base::Rng& rng);

//! A point of interest on the cavity surface.
struct Landmark {
  Vec3 position_m;           //!< [m]
  Vec3 normal;               //!< unit normal into the cavity
  std::uint32_t vertex = 0;  //!< nearest mesh vertex
};

//! The organ mesh with per-vertex annotations.
struct Organ {
  OrganParams params;      //!< as built (for a file: nominal defaults, see from_file)
  bool from_file = false;  //!< true when read from a mesh file
  std::string source;      //!< "parametric" or the file name
  //! Closed, outward-oriented: the solid is the uterine wall, so the normals of the cavity surface
  //! point into the cavity. Tissue: endometrium on the cavity surface, myometrium on the outer wall.
  TriangleMesh mesh;
  std::vector<Region> region;        //!< one per vertex
  std::vector<std::uint8_t> cavity;  //!< 1 for vertices of the cavity (inner) surface
  //! For each cavity vertex the outer-wall vertex it is anchored to (physics), else -1.
  std::vector<std::int32_t> wall_partner;
  Landmark left_ostium;
  Landmark right_ostium;
  Vec3 axis = Vec3::UnitZ();      //!< unit uterine axis, external os -> fundus, after version
  double cavity_volume_m3 = 0.0;  //!< volume enclosed by the cavity surface closed at the external os
  //! [m] the wall fusion bounds its corrections by: the parameter, or for a file the median distance
  //! from a cavity vertex to the nearest outer-wall vertex
  double wall_thickness_m = 0.0;
  //! [m] the typical free depth in front of the body's wall that drawn sizes are fitted to: ap_depth,
  //! or for a file the median along the normal of the body's (not the canal's) cavity vertices
  double free_depth_m = 0.0;
};

//! Builds the parametric organ; deterministic. The error names the first invalid parameter.
Expected<Organ> build_organ(const OrganParams& params);

//! An organ from an arbitrary triangle mesh in the organ frame (see the top of this file). The mesh
//! must be a closed, consistently oriented, outward-facing 2-manifold without self-intersections;
//! cavity vertices are those whose outward normal ray hits the mesh again; regions and ostia are
//! derived from the cavity's extent along z. `name` appears in errors.
Expected<Organ> organ_from_mesh(TriangleMesh mesh, const std::string& name);

//! Reads a .ply/.obj/.off/.stl file (millimetres) and builds the organ from it.
//! The bounding-box diagonal a loaded organ mesh may have [mm]: a uterus with its cervix is about
//! 70-90 mm long (docs/fusion.md); the wide range still catches a file in metres or micrometres.
inline constexpr double kOrganAcrossMinMm = 30.0;
inline constexpr double kOrganAcrossMaxMm = 400.0;
//! An organ mesh whose size is no uterus in millimetres (a unit mistake) is refused, saying which.
Status check_organ_size(const TriangleMesh& mesh, const std::string& name);
Expected<Organ> load_organ(const std::filesystem::path& path);

//! Area-weighted unit vertex normals of a mesh.
std::vector<Vec3> vertex_normals(const TriangleMesh& mesh);

}  // namespace hysim::pathology
