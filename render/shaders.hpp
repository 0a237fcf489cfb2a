// GLSL 3.30 core sources of the two passes: scene (tissue shading) and lens (distortion + round
// mask). The HUD is Dear ImGui's (render/hud.hpp).
#pragma once

#include <string>

namespace hysim::render::shaders {

extern const char* const kSceneVertex;
extern const char* const kSceneFragmentTemplate;
//! The scene fragment shader with the tissue table of render/tissue_look.hpp filled in.
std::string scene_fragment();
extern const char* const kLensVertex;
extern const char* const kLensFragment;

}  // namespace hysim::render::shaders
