// GLSL 3.30 core sources of the three passes: scene (tissue shading), lens (distortion + round
// mask) and overlay (2D gauges and text).
#pragma once

#include <string>

namespace hysim::render::shaders {

extern const char* const kSceneVertex;
extern const char* const kSceneFragmentTemplate;
//! The scene fragment shader with the tissue table of render/tissue_look.hpp filled in.
std::string scene_fragment();
extern const char* const kLensVertex;
extern const char* const kLensFragment;
extern const char* const kOverlayVertex;
extern const char* const kOverlayFragment;

}  // namespace hysim::render::shaders
