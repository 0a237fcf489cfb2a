// Test support: a cavity-like stand-in for the fused scene that physics can build without the
// pathology module (closed ellipsoidal wall in layers, anchored outer layer, one pathology bump),
// for the physics tests and the physics benchmark. Not part of the production library.
#pragma once

#include <cstdint>

#include "physics/lattice.hpp"
#include "physics/model.hpp"

namespace hysim::physics {

//! Which pathology the stand-in carries.
enum class Pathology : std::uint8_t { none, myoma, polyp };

//! The stand-in cavity: inner ellipsoid of semi-axes (a, b, c), wall of `layers` layers over
//! `wall_thickness`, the outer layer fixed; `around` x `rings` nodes per layer plus two poles.
struct CavitySpec {
  double semi_axes_m[3] = {14.0e-3, 5.0e-3, 18.0e-3};  //!< inner surface: width/2, AP/2, length/2 [m]
  double wall_thickness_m = 6.0e-3;                    //!< inner to outer layer [m]
  int layers = 4;                                      //!< >= 2; layer 0 endometrium, outer fixed
  int around = 96;                                     //!< nodes around each ring, >= 8
  int rings = 34;                                      //!< rings between the poles, >= 3
  Pathology pathology = Pathology::myoma;
  double pathology_radius_m = 6.0e-3;  //!< base radius of the bump [m]
  double pathology_height_m = 5.0e-3;  //!< how far it reaches into the cavity [m]
};

//! The stand-in with its metadata: where the pathology sits, for probing it.
struct CavityScene {
  ModelBuilder builder;
  Vec3 pathology_apex_m = Vec3::Zero();  //!< innermost point of the bump [m]
  Vec3 pathology_normal = Vec3::Zero();  //!< unit direction from the apex into the cavity
  Vec3 wall_point_m = Vec3::Zero();      //!< a point of plain endometrium on the opposite wall [m]
  Vec3 wall_normal = Vec3::Zero();       //!< unit direction from it into the cavity
};
CavityScene make_cavity(const CavitySpec& spec);

}  // namespace hysim::physics
