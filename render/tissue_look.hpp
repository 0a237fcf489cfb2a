// How each tissue looks under the headlight: the one table the scene shader is generated from
// (docs/render.md, "Shading"; colours are linear-light albedos).
#pragma once

#include <array>

#include "render/mesh_view.hpp"

namespace hysim::render {

struct TissueLook {
  float albedo[3];  //!< linear RGB reflectance [0, 1]
  float specular;   //!< wet specular reflectance [-]
  float shininess;  //!< Blinn-Phong exponent [-]; higher = smaller, sharper glints
  float vessels;    //!< weight of the procedural vessel pattern [0, 1]
};

//! Indexed by Tissue. Endometrium pink and glistening with a visible vessel network; myometrium
//! deeper red; myoma whitish and dull (dense fibrous tissue); polyp tan and glistening (paper 2.2).
inline constexpr std::array<TissueLook, kTissueCount> kTissueLooks{{
    {{0.80f, 0.21f, 0.20f}, 0.55f, 70.0f, 0.60f},  // endometrium
    {{0.52f, 0.12f, 0.11f}, 0.35f, 40.0f, 0.25f},  // myometrium
    {{0.80f, 0.70f, 0.64f}, 0.22f, 25.0f, 0.35f},  // myoma
    {{0.66f, 0.40f, 0.20f}, 0.60f, 90.0f, 0.30f},  // polyp
    {{0.50f, 0.51f, 0.54f}, 0.90f, 60.0f, 0.00f},  // instrument (steel)
}};

inline const TissueLook& look(Tissue t) { return kTissueLooks[static_cast<std::size_t>(t)]; }

}  // namespace hysim::render
