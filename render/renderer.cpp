#include "render/renderer.hpp"

#define GL_GLEXT_PROTOTYPES 1
#define GLFW_INCLUDE_NONE
#include <GL/glcorearb.h>
#include <GLFW/glfw3.h>

#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>
#include <vector>

#include "render/geometry.hpp"
#include "render/hud.hpp"
#include "render/imgui_layer.hpp"
#include "render/shaders.hpp"

namespace hysim::render {
namespace {

// GLFW is process-global: initialised by the first renderer, terminated with the last one.
int g_glfw_users = 0;
std::string g_glfw_error;

void on_glfw_error(int code, const char* text) {
  g_glfw_error = std::string(text ? text : "unknown") + " (GLFW error " + std::to_string(code) + ")";
}

// Keeps the loaded Mesa DRI driver mapped for the life of the process (RTLD_NODELETE on what is
// already loaded): a later renderer does not reload Mesa and LLVM, and LeakSanitizer still sees
// the driver's globals at exit instead of reporting their allocations as leaks after dlclose.
void pin_gl_driver() {
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void*) {
        const char* name = info->dlpi_name;
        const std::size_t n = name ? std::strlen(name) : 0;
        if (n > 7 && std::strcmp(name + n - 7, "_dri.so") == 0) {
          if (void* handle = dlopen(name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE)) dlclose(handle);
        }
        return 0;
      },
      nullptr);
}

constexpr float kSceneMarginRad = 0.02f;  // scene pass covers slightly more than the lens for bilinear taps

struct GpuMesh {
  GLuint vao = 0, positions = 0, normals = 0, tissue = 0, indices = 0;
  GLsizei index_count = 0;
  std::size_t vertex_capacity = 0, index_capacity = 0;

  void create() {
    glGenVertexArrays(1, &vao);
    GLuint buffers[4];
    glGenBuffers(4, buffers);
    positions = buffers[0];
    normals = buffers[1];
    tissue = buffers[2];
    indices = buffers[3];
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, positions);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glBindBuffer(GL_ARRAY_BUFFER, normals);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glBindBuffer(GL_ARRAY_BUFFER, tissue);
    glEnableVertexAttribArray(2);
    glVertexAttribIPointer(2, 1, GL_UNSIGNED_BYTE, 0, nullptr);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices);
    glBindVertexArray(0);
  }
  void destroy() {
    const GLuint buffers[4] = {positions, normals, tissue, indices};
    if (vao != 0) glDeleteBuffers(4, buffers);
    if (vao != 0) glDeleteVertexArrays(1, &vao);
    vao = 0;
  }
  // Same size as last frame: overwrite in place; else reallocate (orphaning the old storage).
  static void fill(GLenum target, GLuint buffer, const void* data, std::size_t bytes, std::size_t& capacity) {
    glBindBuffer(target, buffer);
    if (bytes > capacity || bytes < capacity / 2) {
      glBufferData(target, static_cast<GLsizeiptr>(bytes), data, GL_STREAM_DRAW);
      capacity = bytes;
    } else {
      glBufferSubData(target, 0, static_cast<GLsizeiptr>(bytes), data);
    }
  }
  void upload(const float* p, const float* n, const Tissue* t, std::size_t vertices, const std::uint32_t* idx,
              std::size_t count) {
    glBindVertexArray(vao);
    std::size_t vcap = vertex_capacity, ncap = vertex_capacity, tcap = vertex_capacity / 12;
    fill(GL_ARRAY_BUFFER, positions, p, 12 * vertices, vcap);
    fill(GL_ARRAY_BUFFER, normals, n, 12 * vertices, ncap);
    fill(GL_ARRAY_BUFFER, tissue, t, vertices, tcap);
    vertex_capacity = vcap;
    fill(GL_ELEMENT_ARRAY_BUFFER, indices, idx, 4 * count, index_capacity);
    index_count = static_cast<GLsizei>(count);
    glBindVertexArray(0);
  }
  void draw() const {
    if (index_count == 0) return;
    glBindVertexArray(vao);
    glDrawElements(GL_TRIANGLES, index_count, GL_UNSIGNED_INT, nullptr);
  }
};

Expected<GLuint> compile(GLenum kind, const char* source, const char* name) {
  const GLuint shader = glCreateShader(kind);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok == 0) {
    std::array<char, 4096> log{};
    glGetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
    glDeleteShader(shader);
    return fail(ErrorKind::internal, std::string("GLSL ") + name + " does not compile: " + log.data());
  }
  return shader;
}

Expected<GLuint> link(const char* vertex, const char* fragment, const char* name) {
  auto vs = compile(GL_VERTEX_SHADER, vertex, name);
  if (!vs) return vs.error();
  auto fs = compile(GL_FRAGMENT_SHADER, fragment, name);
  if (!fs) {
    glDeleteShader(vs.value());
    return fs.error();
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs.value());
  glAttachShader(program, fs.value());
  glLinkProgram(program);
  glDeleteShader(vs.value());
  glDeleteShader(fs.value());
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok == 0) {
    std::array<char, 4096> log{};
    glGetProgramInfoLog(program, static_cast<GLsizei>(log.size()), nullptr, log.data());
    glDeleteProgram(program);
    return fail(ErrorKind::internal, std::string("GLSL ") + name + " does not link: " + log.data());
  }
  return program;
}

GLint loc(GLuint program, const char* name) { return glGetUniformLocation(program, name); }

// Colour texture + depth renderbuffer; the colour is sampled (scene pass) or read back (output).
struct Target {
  GLuint fbo = 0, colour = 0, depth = 0;
  int width = 0, height = 0;

  Status resize(int w, int h) {
    if (w == width && h == height && fbo != 0) return {};
    destroy();
    width = w;
    height = h;
    glGenFramebuffers(1, &fbo);
    glGenTextures(1, &colour);
    glGenRenderbuffers(1, &depth);
    glBindTexture(GL_TEXTURE_2D, colour);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      return fail(ErrorKind::internal, "framebuffer " + std::to_string(w) + "x" + std::to_string(h) +
                                           " incomplete (status " + std::to_string(status) + ")");
    return {};
  }
  void destroy() {
    if (fbo != 0) glDeleteFramebuffers(1, &fbo);
    if (colour != 0) glDeleteTextures(1, &colour);
    if (depth != 0) glDeleteRenderbuffers(1, &depth);
    fbo = colour = depth = 0;
    width = height = 0;
  }
};

// Shaft frame (x right, y up, z along the shaft) after lens roll, as a model matrix at the tip.
glm::mat4 shaft_matrix(const EndoscopeCamera& camera) {
  EndoscopeCamera straight = camera;
  straight.oblique_deg = 0.0f;
  const CameraFrame f = camera_frame(straight);
  glm::mat4 m(1.0f);
  m[0] = glm::vec4(f.right, 0.0f);
  m[1] = glm::vec4(f.up, 0.0f);
  m[2] = glm::vec4(f.forward, 0.0f);
  m[3] = glm::vec4(f.position, 1.0f);
  return m;
}

// GLFW's code of each Key, in the enum's order.
constexpr int kGlfwKey[] = {GLFW_KEY_LEFT, GLFW_KEY_RIGHT, GLFW_KEY_UP, GLFW_KEY_DOWN,   GLFW_KEY_W,
                            GLFW_KEY_S,    GLFW_KEY_Q,     GLFW_KEY_A,  GLFW_KEY_E,      GLFW_KEY_D,
                            GLFW_KEY_I,    GLFW_KEY_K,     GLFW_KEY_L,  GLFW_KEY_J,      GLFW_KEY_SPACE,
                            GLFW_KEY_C,    GLFW_KEY_X,     GLFW_KEY_V,  GLFW_KEY_ESCAPE, GLFW_KEY_ENTER};
static_assert(std::size(kGlfwKey) == kKeyCount);

// Blob spheres: coarse (they are a few pixels to a few dozen across), normals outward.
constexpr int kBlobRings = 8, kBlobSegments = 12;

bool same_instrument(const Instrument& a, const Instrument& b) {
  return a.kind == b.kind && a.extension_m == b.extension_m && a.jaw_opening_deg == b.jaw_opening_deg;
}

}  // namespace

struct Renderer::Impl {
  RendererOptions options;
  GLFWwindow* window = nullptr;
  GLuint scene_program = 0, lens_program = 0;
  GLuint empty_vao = 0;
  GpuMesh mesh, tool, scope, blobs;
  SceneMesh blob_mesh;  // this frame's blobs as spheres, rebuilt on upload (storage reused)
  std::array<std::uint32_t, kKeyCount> presses{};
  Instrument tool_shape{};
  bool tool_built = false;
  Target scene, output;
  std::vector<float> normals;  // scratch for recomputed normals, reused every frame
  std::vector<Tissue> tissue;  // scratch when the view has no labels
  std::vector<Ostium> ostia;
  std::vector<float> positions_m;      // the mesh as uploaded [m], for the inside test
  std::vector<std::uint32_t> indices;  // its triangles
  bool closed = false;                 // closed_oriented(indices)
  bool cull_back_faces = false;        // this scene pass draws the mesh's front faces only
  glm::vec3 box_min{0.0f}, box_max{0.0f};
  Style style;
  ViewMode mode = ViewMode::endoscope;
  bool open = true;
  bool ui = false;                    // a band for the caller's interface in this window
  std::unique_ptr<ImguiLayer> imgui;  // the HUD's and the interface's; a window's made at creation
  std::function<void()> ui_frame;     // the caller's widgets, per present() (band) or draw() (over the frame)
  double scroll_notches = 0.0;        // vertical wheel notches since the window opened
  float scale = 1.0f;                 // content scale of the interface

  ~Impl() {
    if (window == nullptr) return;
    glfwMakeContextCurrent(window);
    imgui.reset();
    mesh.destroy();
    blobs.destroy();
    tool.destroy();
    scope.destroy();
    scene.destroy();
    output.destroy();
    glDeleteVertexArrays(1, &empty_vao);
    for (const GLuint p : {scene_program, lens_program})
      if (p != 0) glDeleteProgram(p);
    glfwMakeContextCurrent(nullptr);
    glfwDestroyWindow(window);
  }

  void draw_scene_pass(const glm::mat4& view_proj, const glm::vec3& eye, const glm::vec3& forward, int outside,
                       const EndoscopeCamera& camera) {
    glUseProgram(scene_program);
    glUniformMatrix4fv(loc(scene_program, "u_view_proj"), 1, GL_FALSE, glm::value_ptr(view_proj));
    glUniform3fv(loc(scene_program, "u_eye"), 1, glm::value_ptr(eye));
    glUniform3fv(loc(scene_program, "u_forward"), 1, glm::value_ptr(forward));
    glUniform1i(loc(scene_program, "u_outside"), outside);
    glUniform1f(loc(scene_program, "u_gain"), style.headlight_gain);
    glUniform1f(loc(scene_program, "u_extinction"), style.fluid_extinction_per_m);
    glUniform1i(loc(scene_program, "u_petechiae"), style.polyp_petechiae ? 1 : 0);
    std::array<glm::vec4, kMaxOstia> o{};
    for (std::size_t i = 0; i < ostia.size(); ++i)
      o[i] = glm::vec4(ostia[i].centre_m[0], ostia[i].centre_m[1], ostia[i].centre_m[2], ostia[i].radius_m);
    glUniform4fv(loc(scene_program, "u_ostia"), static_cast<GLsizei>(kMaxOstia), glm::value_ptr(o[0]));
    glUniform1i(loc(scene_program, "u_ostia_count"), static_cast<GLint>(ostia.size()));
    const BloodInFluid& blood = style.blood;
    const int plumes = std::clamp(blood.plume_count, 0, 8);
    glUniform1f(loc(scene_program, "u_blood_fraction"), std::isfinite(blood.fraction) ? blood.fraction : 0.0f);
    glUniform1f(loc(scene_program, "u_blood_extinction"), blood.extinction_per_m);
    glUniform1i(loc(scene_program, "u_plume_count"), plumes);
    glUniform4fv(loc(scene_program, "u_plumes"), 8, &blood.plumes[0][0]);
    glUniform1fv(loc(scene_program, "u_plume_fraction"), 8, blood.plume_fraction);
    const glm::mat4 identity(1.0f), shaft = shaft_matrix(camera);
    glEnable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    // Instrument (and, outside, the scope) first, opaque.
    glUniform1f(loc(scene_program, "u_alpha"), 1.0f);
    glUniformMatrix4fv(loc(scene_program, "u_model"), 1, GL_FALSE, glm::value_ptr(shaft));
    tool.draw();
    // Free pieces floating in the fluid, opaque: they hide what lies behind them.
    glUniformMatrix4fv(loc(scene_program, "u_model"), 1, GL_FALSE, glm::value_ptr(identity));
    blobs.draw();
    glUniformMatrix4fv(loc(scene_program, "u_model"), 1, GL_FALSE, glm::value_ptr(shaft));
    if (outside == 1) {
      scope.draw();
      // The organ as a translucent shell so the scope inside stays visible.
      glEnable(GL_BLEND);
      glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      glDepthMask(GL_FALSE);
      glUniform1f(loc(scene_program, "u_alpha"), 0.35f);
    }
    glUniformMatrix4fv(loc(scene_program, "u_model"), 1, GL_FALSE, glm::value_ptr(identity));
    if (cull_back_faces) {
      glEnable(GL_CULL_FACE);
      glFrontFace(GL_CCW);
      glCullFace(GL_BACK);
    }
    mesh.draw();
    glDisable(GL_CULL_FACE);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }

  Status draw_endoscope(const EndoscopeCamera& camera) {
    const float theta_max = glm::radians(0.5f * camera.fov_deg);
    const float theta_scene = theta_max + kSceneMarginRad;
    // Scene texture resolution: the lens magnifies the centre by kappa tan(theta_max) / tan(kappa theta_max).
    const float k = camera.distortion;
    const float magnification =
        k < 1e-3f ? std::tan(theta_max) / theta_max : k * std::tan(theta_max) / std::tan(k * theta_max);
    const ImageCircle circle = image_circle(options.width, options.height);
    const int size =
        std::clamp(static_cast<int>(std::ceil(2.0f * circle.radius_px * magnification * options.supersampling *
                                              std::tan(theta_scene) / std::tan(theta_max))),
                   64, 4096);
    if (auto status = scene.resize(size, size); !status) return status;
    const CameraFrame f = camera_frame(camera);
    const glm::mat4 view = glm::lookAt(f.position, f.position + f.forward, f.up);
    const glm::mat4 proj = glm::perspective(2.0f * theta_scene, 1.0f, camera.near_m, camera.far_m);
    glBindFramebuffer(GL_FRAMEBUFFER, scene.fbo);
    glViewport(0, 0, size, size);
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    // With the lens in the fluid (outside the closed tissue surface: winding number 0) every
    // surface it can see faces it; a back face is seen from inside tissue, e.g. the organ's outer
    // surface where the scope has pressed the cavity wall past it, and is not drawn. Only for a
    // mesh whose faces face out of the tissue (positive volume): one wound inwards is drawn whole.
    cull_back_faces = closed && signed_volume_m3(positions_m, indices) > 0.0 &&
                      std::abs(winding_number(positions_m, indices, f.position)) < 0.5;
    draw_scene_pass(proj * view, f.position, f.forward, 0, camera);
    cull_back_faces = false;

    // Lens pass: distortion and round mask into the output frame.
    glBindFramebuffer(GL_FRAMEBUFFER, output.fbo);
    glViewport(0, 0, options.width, options.height);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDisable(GL_DEPTH_TEST);
    glUseProgram(lens_program);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, scene.colour);
    glUniform1i(loc(lens_program, "u_scene"), 0);
    glUniform2f(loc(lens_program, "u_centre"), circle.centre_px.x,
                static_cast<float>(options.height) - circle.centre_px.y);
    glUniform1f(loc(lens_program, "u_radius"), circle.radius_px);
    glUniform1f(loc(lens_program, "u_kappa"), camera.distortion);
    glUniform1f(loc(lens_program, "u_theta_max"), theta_max);
    glUniform1f(loc(lens_program, "u_tan_scene"), std::tan(theta_scene));
    glBindVertexArray(empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    return {};
  }

  void draw_outside(const EndoscopeCamera& camera) {
    // The instructor's camera: outside the organ's bounding sphere, looking at its centre.
    const glm::vec3 centre = 0.5f * (box_min + box_max);
    const float radius = std::max(0.5f * glm::length(box_max - box_min), 0.01f);
    const glm::vec3 eye = centre + 2.6f * radius * glm::normalize(glm::vec3(1.0f, 0.55f, 0.35f));
    const glm::mat4 view = glm::lookAt(eye, centre, glm::vec3(0.0f, 1.0f, 0.0f));
    const float aspect = static_cast<float>(options.width) / static_cast<float>(options.height);
    const glm::mat4 proj = glm::perspective(glm::radians(45.0f), aspect, 0.1f * radius, 10.0f * radius);
    glBindFramebuffer(GL_FRAMEBUFFER, output.fbo);
    glViewport(0, 0, options.width, options.height);
    glClearColor(0.07f, 0.08f, 0.10f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    draw_scene_pass(proj * view, eye, glm::normalize(centre - eye), 1, camera);
  }

  // The HUD and (over the frame, in a window) the caller's interface, in one ImGui frame drawn
  // 1:1 into the output frame. An offscreen renderer makes its ImGui context on first use.
  Status draw_imgui(const Hud& hud) {
    const bool interface = options.window && options.ui_over_frame && ui_frame;
    if (!hud.visible && !interface) return {};
    if (!imgui) imgui = ImguiLayer::create(window, false, scale);
    if (!imgui) return fail(ErrorKind::device, "Dear ImGui cannot set up its OpenGL3 backend");
    glBindFramebuffer(GL_FRAMEBUFFER, output.fbo);
    glViewport(0, 0, options.width, options.height);
    glDisable(GL_DEPTH_TEST);
    imgui->begin_frame(options.width, options.height);
    if (hud.visible) draw_hud(hud, hud_layout(hud, options.width, options.height, scale));
    if (interface) ui_frame();
    imgui->end_frame();
    return {};
  }
};

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Renderer::~Renderer() {
  const bool had_window = impl_ && impl_->window != nullptr;
  impl_.reset();
  if (had_window && --g_glfw_users == 0) glfwTerminate();
}

Expected<std::unique_ptr<Renderer>> Renderer::create(const RendererOptions& options) {
  if (options.width < 64 || options.width > 4096 || options.height < 64 || options.height > 4096)
    return fail(ErrorKind::bad_input, "renderer size " + std::to_string(options.width) + "x" +
                                          std::to_string(options.height) + " px outside [64, 4096]");
  if (options.ui_width < 0 || options.ui_width > 2048)
    return fail(ErrorKind::bad_input,
                "renderer interface band " + std::to_string(options.ui_width) + " px outside [0, 2048]");
  if (!(options.supersampling >= 0.5f && options.supersampling <= 2.0f))
    return fail(ErrorKind::bad_input,
                "renderer supersampling " + std::to_string(options.supersampling) + " outside [0.5, 2]");
  if (g_glfw_users == 0) {
    glfwSetErrorCallback(on_glfw_error);
    g_glfw_error.clear();
    if (glfwInit() != GLFW_TRUE)
      return fail(ErrorKind::device, "no OpenGL context: cannot initialise GLFW: " + g_glfw_error +
                                         "; run with a display, or headless under xvfb-run");
  }
  ++g_glfw_users;
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, options.window ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
  g_glfw_error.clear();
  const int band = options.window ? options.ui_width : 0;
  impl->window = glfwCreateWindow(options.width + band, options.height, options.title.c_str(), nullptr, nullptr);
  if (impl->window == nullptr) {
    if (--g_glfw_users == 0) glfwTerminate();
    return fail(ErrorKind::device, "no OpenGL 3.3 core context: " + g_glfw_error);
  }
  glfwMakeContextCurrent(impl->window);
  pin_gl_driver();
  glfwSwapInterval(0);  // never block the caller on vsync
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  std::unique_ptr<Renderer> renderer(new Renderer(std::move(impl)));
  Impl& r = *renderer->impl_;
  if (major * 10 + minor < 33)
    return fail(ErrorKind::device,
                "OpenGL " + std::to_string(major) + "." + std::to_string(minor) + " is too old: need 3.3 core");
  const std::string scene_fragment = shaders::scene_fragment();
  auto scene = link(shaders::kSceneVertex, scene_fragment.c_str(), "scene");
  if (!scene) return scene.error();
  r.scene_program = scene.value();
  auto lens = link(shaders::kLensVertex, shaders::kLensFragment, "lens");
  if (!lens) return lens.error();
  r.lens_program = lens.value();
  glGenVertexArrays(1, &r.empty_vao);
  r.mesh.create();
  r.blobs.create();
  r.tool.create();
  r.scope.create();
  const SceneMesh scope = scope_mesh();
  r.scope.upload(scope.positions_m.data(), scope.normals.data(), scope.tissue.data(), scope.vertex_count(),
                 scope.indices.data(), scope.indices.size());
  if (auto status = r.output.resize(options.width, options.height); !status) return status.error();
  glfwSetWindowUserPointer(r.window, &r);
  glfwSetKeyCallback(r.window, [](GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS) return;
    auto* self = static_cast<Impl*>(glfwGetWindowUserPointer(w));
    if (self->imgui && self->imgui->wants_keyboard()) return;  // typed into a text field
    for (std::size_t k = 0; k < kKeyCount; ++k)
      if (kGlfwKey[k] == key) ++self->presses[k];
    if (key == GLFW_KEY_O) self->mode = self->mode == ViewMode::endoscope ? ViewMode::outside : ViewMode::endoscope;
    if (key == GLFW_KEY_ESCAPE && self->options.escape_closes) glfwSetWindowShouldClose(w, GLFW_TRUE);
  });
  glfwSetScrollCallback(r.window, [](GLFWwindow* w, double, double dy) {
    static_cast<Impl*>(glfwGetWindowUserPointer(w))->scroll_notches += dy;
  });
  if (options.window) {
    // High-DPI: the monitor's content scale, less what the framebuffer's own scale already gives.
    float sx = 1.0f, sy = 1.0f;
    glfwGetWindowContentScale(r.window, &sx, &sy);
    int fw = 0, fh = 0, ww = 0, wh = 0;
    glfwGetFramebufferSize(r.window, &fw, &fh);
    glfwGetWindowSize(r.window, &ww, &wh);
    const float framebuffer_scale = ww > 0 && fw > 0 ? static_cast<float>(fw) / static_cast<float>(ww) : 1.0f;
    const float content = std::isfinite(sx) && sx > 0.0f ? sx : 1.0f;
    r.scale = std::clamp(content / framebuffer_scale, 1.0f, 4.0f);
    // After the renderer's key and scroll callbacks, so ImGui's callbacks chain to them.
    r.imgui = ImguiLayer::create(r.window, true, r.scale);
    if (!r.imgui) return fail(ErrorKind::device, "Dear ImGui cannot set up its GLFW/OpenGL3 backends");
    r.ui = band > 0;
  }
  if (const GLenum error = glGetError(); error != GL_NO_ERROR)
    return fail(ErrorKind::internal, "OpenGL error " + std::to_string(error) + " while setting up the renderer");
  return renderer;
}

Status Renderer::upload(const MeshView& view) {
  if (const std::string problem = check_mesh_view(view); !problem.empty())
    return fail(ErrorKind::bad_input, "mesh view: " + problem);
  Impl& r = *impl_;
  glfwMakeContextCurrent(r.window);
  const std::size_t n = view.vertex_count();
  const float* normals = view.normals.data();
  if (view.normals.empty()) {
    compute_vertex_normals(view.positions_m, view.indices, r.normals);
    normals = r.normals.data();
  }
  const Tissue* tissue = view.tissue.data();
  if (view.tissue.empty()) {
    r.tissue.assign(n, Tissue::endometrium);
    tissue = r.tissue.data();
  }
  r.mesh.upload(view.positions_m.data(), normals, tissue, n, view.indices.data(), view.indices.size());
  // A CPU copy for the endoscope's inside test (draw); closedness only when the triangles change.
  r.positions_m.assign(view.positions_m.begin(), view.positions_m.end());
  if (!std::equal(view.indices.begin(), view.indices.end(), r.indices.begin(), r.indices.end())) {
    r.indices.assign(view.indices.begin(), view.indices.end());
    r.closed = closed_oriented(r.indices);
  }
  r.ostia.assign(view.ostia.begin(), view.ostia.end());
  SceneMesh& b = r.blob_mesh;
  b.positions_m.clear();
  b.normals.clear();
  b.indices.clear();
  b.tissue.clear();
  for (const Blob& blob : view.blobs)
    b.add_ellipsoid(glm::vec3(blob.centre_m[0], blob.centre_m[1], blob.centre_m[2]), glm::vec3(blob.radius_m),
                    blob.tissue, kBlobRings, kBlobSegments);
  r.blobs.upload(b.positions_m.data(), b.normals.data(), b.tissue.data(), b.vertex_count(), b.indices.data(),
                 b.indices.size());
  r.box_min = glm::vec3(0.0f);
  r.box_max = glm::vec3(0.0f);
  for (std::size_t v = 0; v < n; ++v) {
    const glm::vec3 p(view.positions_m[3 * v], view.positions_m[3 * v + 1], view.positions_m[3 * v + 2]);
    r.box_min = v == 0 ? p : glm::min(r.box_min, p);
    r.box_max = v == 0 ? p : glm::max(r.box_max, p);
  }
  return {};
}

Status Renderer::draw(const EndoscopeCamera& camera, const Instrument& instrument, const Hud& hud) {
  if (const std::string problem = check_camera(camera); !problem.empty()) return fail(ErrorKind::bad_input, problem);
  if (!(instrument.extension_m >= 0.0f && instrument.extension_m <= 0.040f))
    return fail(ErrorKind::bad_input,
                "instrument extension " + std::to_string(1000.0f * instrument.extension_m) + " mm outside [0, 40]");
  if (!(instrument.jaw_opening_deg >= 0.0f && instrument.jaw_opening_deg <= 60.0f))
    return fail(ErrorKind::bad_input,
                "instrument jaw opening " + std::to_string(instrument.jaw_opening_deg) + " deg outside [0, 60]");
  Impl& r = *impl_;
  glfwMakeContextCurrent(r.window);
  if (!r.tool_built || !same_instrument(instrument, r.tool_shape)) {
    const SceneMesh tool = instrument_mesh(instrument);
    r.tool.upload(tool.positions_m.data(), tool.normals.data(), tool.tissue.data(), tool.vertex_count(),
                  tool.indices.data(), tool.indices.size());
    r.tool_shape = instrument;
    r.tool_built = true;
  }
  if (r.mode == ViewMode::endoscope) {
    if (auto status = r.draw_endoscope(camera); !status) return status;
  } else {
    r.draw_outside(camera);
  }
  if (auto status = r.draw_imgui(hud); !status) return status;
  glBindVertexArray(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (const GLenum error = glGetError(); error != GL_NO_ERROR)
    return fail(ErrorKind::internal, "OpenGL error " + std::to_string(error) + " while drawing");
  return {};
}

Image Renderer::read_pixels() const {
  const Impl& r = *impl_;
  glfwMakeContextCurrent(r.window);
  Image image;
  image.width = r.options.width;
  image.height = r.options.height;
  const std::size_t row = 3u * static_cast<std::size_t>(image.width);
  std::vector<std::uint8_t> bottom_up(row * static_cast<std::size_t>(image.height));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, r.output.fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, image.width, image.height, GL_RGB, GL_UNSIGNED_BYTE, bottom_up.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  image.rgb.resize(bottom_up.size());
  for (int y = 0; y < image.height; ++y)
    std::copy_n(&bottom_up[row * static_cast<std::size_t>(image.height - 1 - y)], row,
                &image.rgb[row * static_cast<std::size_t>(y)]);
  return image;
}

Style& Renderer::style() { return impl_->style; }
ViewMode Renderer::view_mode() const { return impl_->mode; }
void Renderer::set_view_mode(ViewMode mode) { impl_->mode = mode; }

void Renderer::present() {
  Impl& r = *impl_;
  if (!r.options.window) return;
  glfwMakeContextCurrent(r.window);
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(r.window, &fw, &fh);
  // The frame fills the window right of the interface band (the band scales with the framebuffer).
  const int total = r.options.width + (r.ui ? r.options.ui_width : 0);
  const int x0 = r.ui ? fw * r.options.ui_width / std::max(1, total) : 0;
  if (r.ui) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, fw, fh);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, r.output.fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glBlitFramebuffer(0, 0, r.options.width, r.options.height, x0, 0, fw, fh, GL_COLOR_BUFFER_BIT, GL_LINEAR);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (r.ui && r.ui_frame) {
    glViewport(0, 0, fw, fh);
    r.imgui->begin_window_frame();
    r.ui_frame();
    r.imgui->end_frame();
  }
  glfwSwapBuffers(r.window);
  if (r.imgui) r.imgui->make_current();  // ImGui's GLFW callbacks feed the current context
  glfwPollEvents();
  r.open = glfwWindowShouldClose(r.window) == 0;
}

bool Renderer::window_open() const { return impl_->open; }

bool Renderer::key_down(Key key) const {
  if (!impl_->options.window) return false;
  return glfwGetKey(impl_->window, kGlfwKey[static_cast<std::size_t>(key)]) == GLFW_PRESS;
}

std::uint32_t Renderer::key_presses(Key key) const {
  return impl_->options.window ? impl_->presses[static_cast<std::size_t>(key)] : 0;
}

MouseState Renderer::mouse() const {
  const Impl& r = *impl_;
  MouseState m;
  if (!r.options.window) return m;
  double x = 0.0, y = 0.0;
  glfwGetCursorPos(r.window, &x, &y);
  // Window coordinates to output pixels (the frame fills the window right of a band).
  int ww = 0, wh = 0;
  glfwGetWindowSize(r.window, &ww, &wh);
  const int band = r.ui ? r.options.ui_width : 0;
  const double sx = ww > 0 ? static_cast<double>(r.options.width + band) / ww : 1.0;
  const double sy = wh > 0 ? static_cast<double>(r.options.height) / wh : 1.0;
  m.x_px = static_cast<float>(x * sx - band);
  m.y_px = static_cast<float>(y * sy);
  m.left = glfwGetMouseButton(r.window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  m.right = glfwGetMouseButton(r.window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
  m.scroll_notches = r.scroll_notches;
  m.over_ui = r.imgui && r.imgui->wants_mouse();
  return m;
}

float Renderer::content_scale() const { return impl_->scale; }

void Renderer::close() {
  if (impl_->options.window) glfwSetWindowShouldClose(impl_->window, GLFW_TRUE);
}

void Renderer::set_title(const std::string& title) {
  if (impl_->options.window) glfwSetWindowTitle(impl_->window, title.c_str());
}

void Renderer::set_ui(std::function<void()> frame) {
  if (impl_->ui || (impl_->options.window && impl_->options.ui_over_frame)) impl_->ui_frame = std::move(frame);
}

int Renderer::width() const { return impl_->options.width; }
int Renderer::height() const { return impl_->options.height; }

std::string Renderer::gl_description() const {
  glfwMakeContextCurrent(impl_->window);
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(renderer ? renderer : "?") + ", " + (version ? version : "?");
}

}  // namespace hysim::render
