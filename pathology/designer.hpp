// The pathology designer (paper section 3): a myoma or polyp from a straight skeleton, a NURBS width
// profile and smoothed random perturbation, as a triangle surface plus a mass-spring model.
// All values are SI (metres); millimetres exist only at the user boundary (CLI, files).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "pathology/mesh.hpp"
#include "physics/model.hpp"

namespace hysim::pathology {

enum class PathologyType : std::uint8_t { myoma, polyp };
enum class PolypBase : std::uint8_t { sessile, pedunculated };
const char* to_string(PathologyType type);
const char* to_string(PolypBase base);

//! One octave of the random perturbation d(p) = a0 · r(p) · x (paper section 3).
struct PerturbationOctave {
  double amplitude = 0.0;      //!< a0, displacement relative to the local radius r(p) [-], [0, 0.25]
  double filter_length = 0.0;  //!< Gaussian sigma as a fraction of the grid's extent [-], [0.01, 0.5]
};

//! Submucosal myoma. Either `figo` or `intramural_fraction` fixes how deep it sits in the wall.
struct MyomaParams {
  double diameter_m = 0.020;  //!< sphere diameter [m], [0.002, 0.100]
  //! FIGO type 0 (pedunculated), 1 (< 50 % intramural), 2 (>= 50 % intramural); -1: use the fraction.
  int figo = 1;
  //! Fraction of the diameter below the wall (socket plane Σ) [-], [0, 0.95); used when figo == -1.
  //! FIGO 1 stands for 0.25, FIGO 2 for 0.60 (designer.cpp documents why).
  double intramural_fraction = 0.25;
  std::optional<double> stalk_width_m;   //!< FIGO 0: peduncle diameter [m], [0.0005, diameter); default 0.4·diameter
  std::optional<double> stalk_length_m;  //!< FIGO 0: peduncle length [m], [0.0005, diameter]; default 0.25·diameter
};

//! The clinical FIGO type 0, 1 or 2 of a myoma, also when `figo` is -1 and the intramural fraction
//! decides: FIGO 1 below half the diameter in the wall, FIGO 2 from half on (FIGO 2 is >= 50 %).
int figo_type(const MyomaParams& m);

//! Endometrial polyp: elongated along +z, elliptical cross-section of widths w1 (x) and w2 (y).
struct PolypParams {
  double length_m = 0.012;  //!< axial length including the stalk [m], [0.001, 0.060]
  double width1_m = 0.006;  //!< largest width along x [m], [0.0005, 0.040], <= length
  double width2_m = 0.006;  //!< largest width along y [m], [0.0005, 0.040], <= length
  PolypBase base = PolypBase::sessile;
  //! Pedunculated: stalk width along the larger axis [m], [0.0002, max width); default 0.3·max width.
  std::optional<double> stalk_width_m;
  //! Pedunculated: stalk length [m], [0.0002, 0.8·length]; default 0.35·length.
  std::optional<double> stalk_length_m;
  double split_tip = 0.0;  //!< depth of a cleft across the tip relative to the length [-], [0, 0.3]
};

//! Everything `generate` needs. Unset optionals take documented defaults (see with_defaults).
struct PathologyParams {
  PathologyType type = PathologyType::myoma;
  MyomaParams myoma;
  PolypParams polyp;
  std::uint64_t seed = 1;
  //! Perturbation octaves; unset = the type's default octaves (see default_octaves); an empty list
  //! gives the undistorted design.
  std::optional<std::vector<PerturbationOctave>> octaves;
  std::uint32_t rings = 48;   //!< profile samples from the socket to the tip, pole excluded, [4, 512]
  std::uint32_t points = 32;  //!< points per ring, [8, 512]
};

//! The default octaves of a type: myomas are only slightly bumpy (Table 1: spherical), polyps more.
std::vector<PerturbationOctave> default_octaves(PathologyType type);

//! Fills the unset fields (stalk sizes, octaves) of the chosen type.
PathologyParams with_defaults(const PathologyParams& params);

//! Checks ranges and consistency (paper: "consistency tests have to ensure meaningful values").
//! The error is one line naming the parameter by its CLI flag, its value and the allowed range,
//! e.g. "--stalk-width-mm 30 is out of range: must be in (0, 20) mm (less than --diameter-mm)".
//! Validates `params` after with_defaults; also rejects a stalk on a FIGO 1/2 myoma or sessile polyp.
Status validate(const PathologyParams& params);

//! A designed pathology in its local frame: socket plane Σ = {z = 0}, axis +z, metres.
struct Pathology {
  PathologyType type = PathologyType::myoma;
  PathologyParams params;  //!< the parameters after defaults
  //! Outward CCW triangles, open at the socket; vertex index = ring·points + i (ring 0 = rim on Σ),
  //! the pole (tip) vertex last. Tissue labels myoma or polyp on every vertex.
  TriangleMesh surface;
  std::vector<Vec3> normals;       //!< unit outward vertex normals, one per surface vertex
  std::vector<std::uint32_t> rim;  //!< the socket ring's vertex indices, CCW seen from +z
  std::vector<Vec3> skeleton_m;    //!< [m] skeleton points (0,0,z_j), one per ring; [0] = origin
  //! Nodes: surface vertices (same indices), then skeleton points. Springs: surface, surface_skeleton,
  //! skeleton, surface_shear. Rim and skeleton root nodes are fixed (the wall holds the socket).
  physics::Model model;
  double socket_semi_axis_x_m = 0.0;   //!< [m] socket ellipse semi-axis along x
  double socket_semi_axis_y_m = 0.0;   //!< [m] socket ellipse semi-axis along y
  double height_m = 0.0;               //!< [m] max z of the surface
  double max_width_m = 0.0;            //!< [m] largest extent across the axis (max over x and y widths)
  double nominal_height_m = 0.0;       //!< [m] height of the undistorted design
  double nominal_max_width_m = 0.0;    //!< [m] largest width of the undistorted design
  std::vector<double> displacement_m;  //!< [m] normal displacement d(p) applied per surface vertex
  std::vector<double> local_radius_m;  //!< [m] r(p): distance of each vertex to its skeleton point
};

//! Designs one pathology; deterministic for the same params (bit-identical on every run).
Expected<Pathology> generate(const PathologyParams& params);

//! The surface closed at the socket by a flat fan (one extra centre vertex on Σ): watertight, for
//! export and volume. The first vertices keep the surface's indices.
TriangleMesh capped_surface(const Pathology& pathology);

//! Enclosed volume [m^3] of a closed, outward-oriented mesh (divergence theorem).
double enclosed_volume_m3(const TriangleMesh& mesh);

}  // namespace hysim::pathology
