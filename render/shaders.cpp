#include "render/shaders.hpp"

#include <cstdio>

#include "render/tissue_look.hpp"

namespace hysim::render::shaders {

// World-space position, normal and tissue label per vertex; model maps instrument geometry.
const char* const kSceneVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in uint a_tissue;
uniform mat4 u_model;
uniform mat4 u_view_proj;
out vec3 v_world;
out vec3 v_normal;
flat out uint v_tissue;
void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_world = world.xyz;
  v_normal = mat3(u_model) * a_normal;
  v_tissue = a_tissue;
  gl_Position = u_view_proj * world;
}
)";

// Headlight at the tip with distance falloff, wet Blinn-Phong speculars, procedural vessels and
// petechiae in tissue space [mm], fluid attenuation, dark tubal ostia; tone-mapped to sRGB.
const char* const kSceneFragmentTemplate = R"(#version 330 core
in vec3 v_world;
in vec3 v_normal;
flat in uint v_tissue;
uniform vec3 u_eye;          // [m] light and eye position
uniform vec3 u_forward;      // light cone axis
uniform int u_outside;       // 1: instructor's outside view (no fluid, no cone)
uniform float u_alpha;
uniform float u_gain;
uniform float u_extinction;  // [1/m]
uniform int u_petechiae;
uniform int u_ostia_count;
uniform vec4 u_ostia[4];     // xyz centre [m], w radius [m]
uniform float u_blood_fraction;    // blood volume fraction of the mixed cavity fluid
uniform float u_blood_extinction;  // [1/m] optical depth per metre per unit fraction
uniform int u_plume_count;
uniform vec4 u_plumes[8];          // xyz centre [m], w radius [m]: blood near a bleeder
uniform float u_plume_fraction[8];
out vec4 o_color;

// Tissue table, generated from render/tissue_look.hpp:
// @TISSUE_LOOKS@
const vec3 kVessel = vec3(0.36, 0.03, 0.05);
const vec3 kBlood = vec3(0.30, 0.015, 0.02);
const vec3 kFluid = vec3(0.93, 0.97, 1.0);  // saline tint per unit optical depth
const vec3 kBloodHaze = vec3(0.55, 0.05, 0.04);  // light the blood scatters back: dark red

// Blood crossed by the segment from o along unit d, of length len, through the plume s (xyz,
// radius w), per unit mean fraction: its chord weighted by the plume's parabolic profile at the
// chord's distance from the centre (engine/bleeding.cpp, plume_path).
float plume_path(vec3 o, vec3 d, float len, vec4 s) {
  vec3 oc = o - s.xyz;
  float b = dot(oc, d);
  float miss2 = dot(oc, oc) - b * b;
  float disc = s.w * s.w - miss2;
  if (disc <= 0.0) return 0.0;
  float r = sqrt(disc);
  float chord = max(0.0, min(len, -b + r) - max(0.0, -b - r));
  return chord * (5.0 / 3.0) * disc / (s.w * s.w);
}

float hash(vec3 p) {
  p = fract(p * 0.3183099 + vec3(0.71, 0.113, 0.419));
  p *= 17.0;
  return fract(p.x * p.y * p.z * (p.x + p.y + p.z));
}
float noise(vec3 x) {
  vec3 i = floor(x);
  vec3 f = fract(x);
  f = f * f * (3.0 - 2.0 * f);
  return mix(mix(mix(hash(i), hash(i + vec3(1, 0, 0)), f.x), mix(hash(i + vec3(0, 1, 0)), hash(i + vec3(1, 1, 0)), f.x), f.y),
             mix(mix(hash(i + vec3(0, 0, 1)), hash(i + vec3(1, 0, 1)), f.x), mix(hash(i + vec3(0, 1, 1)), hash(i + vec3(1, 1, 1)), f.x), f.y),
             f.z);
}
// Vessel network: thin bands along the iso-surface noise = 0.5 of a domain-warped field.
float vessels(vec3 p_mm, float freq, float width) {
  vec3 q = p_mm * freq;
  q += 0.8 * vec3(noise(q * 0.5 + 3.1), noise(q * 0.5 + 7.7), noise(q * 0.5 + 1.3));
  float n = noise(q);
  return 1.0 - smoothstep(0.0, width, abs(n - 0.5));
}
// Petechiae: small round spots, one candidate per 1.5 mm cell.
float petechiae(vec3 p_mm) {
  vec3 q = p_mm / 1.5;
  vec3 c = floor(q);
  float spot = 0.0;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k) {
        vec3 cell = c + vec3(i, j, k);
        float h = hash(cell * 1.37 + 0.5);
        if (h < 0.45) continue;
        vec3 centre = cell + vec3(hash(cell + 11.0), hash(cell + 23.0), hash(cell + 37.0));
        float radius = 0.10 + 0.18 * hash(cell + 51.0);
        spot = max(spot, 1.0 - smoothstep(radius * 0.6, radius, length(q - centre)));
      }
  return spot;
}

void main() {
  uint t = min(v_tissue, 4u);
  vec3 p_mm = v_world * 1000.0;
  vec3 to_eye = u_eye - v_world;
  float d = length(to_eye);                    // [m]
  vec3 l = to_eye / max(d, 1e-6);
  vec3 n = normalize(v_normal);
  if (dot(n, l) < 0.0) n = -n;                 // two-sided: the cavity is seen from inside
  // Fine wet-surface relief (bump from the noise gradient) breaks highlights into glints.
  if (t != 4u) {
    float e = 0.08;
    vec3 g = vec3(noise(p_mm * 2.5 + vec3(e, 0, 0)) - noise(p_mm * 2.5 - vec3(e, 0, 0)),
                  noise(p_mm * 2.5 + vec3(0, e, 0)) - noise(p_mm * 2.5 - vec3(0, e, 0)),
                  noise(p_mm * 2.5 + vec3(0, 0, e)) - noise(p_mm * 2.5 - vec3(0, 0, e))) / (2.0 * e);
    n = normalize(n - 0.15 * (g - dot(g, n) * n));
  }
  vec3 albedo = kAlbedo[t];
  float vessel = kVessels[t] * max(vessels(p_mm, 0.35, 0.035), 0.55 * vessels(p_mm + 17.0, 1.1, 0.03));
  albedo = mix(albedo, kVessel, vessel);
  if (t == 3u && u_petechiae != 0) albedo = mix(albedo, kBlood, 0.85 * petechiae(p_mm));
  float ostium = 0.0;
  for (int i = 0; i < u_ostia_count; ++i) {
    float r = u_ostia[i].w;
    float dist = length(v_world - u_ostia[i].xyz);
    // Dark opening inside 0.6 r, then the funnel of the cornual recess darkening out to 2 r.
    ostium = max(ostium, max(1.0 - smoothstep(0.6 * r, r, dist), 0.45 * (1.0 - smoothstep(r, 2.0 * r, dist))));
  }
  float spec_gain = kSpecular[t] * (1.0 - ostium);
  albedo *= 1.0 - 0.95 * ostium;

  // Headlight: inverse-square falloff softened at 8 mm, wide cone around the view axis.
  float d0 = 0.008;
  float cone = (u_outside == 1) ? 1.0 : mix(0.35, 1.0, pow(max(dot(-l, u_forward), 0.0), 2.0));
  float irradiance = u_gain * 2.2 * cone / (1.0 + (d * d) / (d0 * d0));
  float ndl = max(dot(n, l), 0.0);
  vec3 c = albedo * ndl * irradiance;
  c += vec3(spec_gain * pow(ndl, kShininess[t]) * irradiance);  // light at the eye: half vector = l
  if (u_outside == 0) {
    float depth = 2.0 * d * u_extinction;     // light path out and back through the fluid
    c *= mix(vec3(1.0), kFluid, 1.0 - exp(-depth)) * exp(-0.25 * depth);
    // Blood in the fluid (Beer-Lambert, engine/bleeding.hpp): the mixed fluid and the plumes the
    // sight line crosses; the light it scatters back reddens and darkens the view.
    float blood = u_blood_fraction * d;
    for (int i = 0; i < u_plume_count; ++i) blood += u_plume_fraction[i] * plume_path(u_eye, -l, d, u_plumes[i]);
    float kept = exp(-2.0 * u_blood_extinction * blood);
    float haze = 0.03 * u_gain * cone;         // back-scatter under the headlight
    c = c * kept + kBloodHaze * haze * (1.0 - kept);
  } else {
    c = albedo * (0.25 + 0.75 * ndl) + vec3(0.2 * pow(ndl, 30.0));
  }
  c = 1.0 - exp(-1.6 * c);                    // filmic tone curve: highlights roll off, no hard clip
  o_color = vec4(pow(c, vec3(1.0 / 2.2)), u_alpha);
}
)";

// A full-screen triangle.
const char* const kLensVertex = R"(#version 330 core
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";

// Per output pixel: normalised radius -> ray angle (the lens model of render/camera.cpp) -> the
// rectilinear scene texture; black outside the round image, 1 px anti-aliased rim.
const char* const kLensFragment = R"(#version 330 core
uniform sampler2D u_scene;
uniform vec2 u_centre;        // [px] GL window coordinates (y up)
uniform float u_radius;       // [px]
uniform float u_kappa;
uniform float u_theta_max;    // [rad]
uniform float u_tan_scene;    // tan of the scene pass half field of view
out vec4 o_color;
void main() {
  vec2 d = (gl_FragCoord.xy - u_centre) / u_radius;
  float r = length(d);
  float rim = clamp((1.0 - r) * u_radius + 0.5, 0.0, 1.0);
  if (rim <= 0.0) { o_color = vec4(0.0, 0.0, 0.0, 1.0); return; }
  float rr = min(r, 1.0);
  float theta = (u_kappa < 1e-3) ? rr * u_theta_max : atan(rr * tan(u_kappa * u_theta_max)) / u_kappa;
  vec2 dir = (r > 1e-6) ? d / r : vec2(1.0, 0.0);
  vec2 uv = 0.5 + 0.5 * tan(theta) * dir / u_tan_scene;
  vec3 c = texture(u_scene, uv).rgb;
  c *= 1.0 - 0.18 * rr * rr * rr * rr;        // optical vignetting towards the rim
  o_color = vec4(c * rim, 1.0);
}
)";

std::string scene_fragment() {
  std::string albedo = "const vec3 kAlbedo[5] = vec3[5](", specular = "const float kSpecular[5] = float[5](",
              shininess = "const float kShininess[5] = float[5](", vessels = "const float kVessels[5] = float[5](";
  char number[64];
  for (std::size_t i = 0; i < kTissueLooks.size(); ++i) {
    const TissueLook& t = kTissueLooks[i];
    const char* sep = i + 1 < kTissueLooks.size() ? ", " : ");\n";
    std::snprintf(number, sizeof number, "vec3(%.4f, %.4f, %.4f)%s", static_cast<double>(t.albedo[0]),
                  static_cast<double>(t.albedo[1]), static_cast<double>(t.albedo[2]), sep);
    albedo += number;
    std::snprintf(number, sizeof number, "%.4f%s", static_cast<double>(t.specular), sep);
    specular += number;
    std::snprintf(number, sizeof number, "%.4f%s", static_cast<double>(t.shininess), sep);
    shininess += number;
    std::snprintf(number, sizeof number, "%.4f%s", static_cast<double>(t.vessels), sep);
    vessels += number;
  }
  std::string source = kSceneFragmentTemplate;
  const std::string marker = "// @TISSUE_LOOKS@";
  source.replace(source.find(marker), marker.size(), albedo + specular + shininess + vessels);
  return source;
}

}  // namespace hysim::render::shaders
