// GLSL 3.30 core sources of the three passes: scene (tissue shading), lens (distortion + round
// mask) and overlay (2D gauges and text).
#pragma once

namespace hysim::render::shaders {

extern const char* const kSceneVertex;
extern const char* const kSceneFragment;
extern const char* const kLensVertex;
extern const char* const kLensFragment;
extern const char* const kOverlayVertex;
extern const char* const kOverlayFragment;

}  // namespace hysim::render::shaders
