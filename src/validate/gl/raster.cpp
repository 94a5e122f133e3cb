#include "validate/gl/raster.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include <dlfcn.h>
#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <fmt/format.h>

#include "scene/normals.h"
#include "shade/interpolation.h"
#include "scene/texture_sampler.h"
#include "validate/gl/lighting_glsl.h"

namespace shadecast {
namespace {

// ---- the shader pipeline: GLSL mirroring lighting.h ----

const char* vertex_main = R"GLSL(
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in uint a_material;
layout(location = 3) in vec2 a_uv;
uniform mat4 u_projection;
uniform mat4 u_view;
uniform vec3 u_eye;
smooth out vec3 v_position;  // always: the equation is evaluated at the true P (spec)
INTERP out vec3 v_normal;
flat out uint v_material;
INTERP out vec2 v_uv;
#ifdef GOURAUD
INTERP out vec3 v_front;
INTERP out vec3 v_back;
// a textured material's: the unit material's sums per term, both sides (TermLighting)
INTERP out vec3 v_front_a, v_front_d, v_front_s, v_back_a, v_back_d, v_back_s;
#endif
void main() {
  gl_Position = u_projection * (u_view * vec4(a_position, 1.0));
  v_position = a_position;
  v_normal = a_normal;
  v_material = a_material;
  v_uv = a_uv;
#ifdef GOURAUD
  // mirrors prepass.cpp's gouraud_pass: the equation at the vertex, both sides
  Material m = materials[a_material];
  vec3 v = normalize_or(u_eye - a_position, a_normal, 1e-30);
  if (has_maps(m)) {
    Material u = unit_material(m);
    illuminate_terms(a_position, a_normal, v, u, v_front_a, v_front_d, v_front_s);
    illuminate_terms(a_position, -a_normal, v, u, v_back_a, v_back_d, v_back_s);
  } else {
    v_front = illuminate(a_position, a_normal, v, m);
    v_back = illuminate(a_position, -a_normal, v, m);
  }
#endif
}
)GLSL";

const char* fragment_main = R"GLSL(
// "centroid" is a GLSL keyword; corner: xyz and u, corner_v: each corner's v
struct Triangle { vec4 center; vec4 normal; vec4 corner[3]; vec4 corner_v; };
layout(std430, binding = 2) readonly buffer Triangles { Triangle triangles[]; };
uniform vec3 u_eye;
uniform vec3 u_fwd, u_right, u_up2;  // the ray caster's camera (camera.h)
uniform float u_tan_half_fov;
uniform vec2 u_size;
uniform int u_two_sided;
uniform uint u_mesh;
smooth in vec3 v_position;
INTERP in vec3 v_normal;
flat in uint v_material;
INTERP in vec2 v_uv;
#ifdef GOURAUD
INTERP in vec3 v_front;
INTERP in vec3 v_back;
INTERP in vec3 v_front_a, v_front_d, v_front_s, v_back_a, v_back_d, v_back_s;
#endif
layout(location = 0) out vec4 o_color;
layout(location = 1) out uvec2 o_id;
// mirrors texture_coordinates on a triangle (surface.cpp, SeenTriangle): (u, v) at the
// pixel centre in double, the ray through it met with the triangle's plane, and not the
// rasterizer's float interpolation, whose rounding (1e-6 in v) a map minified on the
// base level shows as 2e-4 of colour. Where the two disagree by more than 1/64 of a
// pixel's change the interpolated one stands, so a wrong derivation still shows.
vec2 sample_uv(Triangle t, vec2 interpolated) {
  vec2 tolerance = (1.0 / 64.0) * (abs(dFdx(interpolated)) + abs(dFdy(interpolated))) + 1e-6 * (1.0 + abs(interpolated));
  double w = double(u_size.x), h = double(u_size.y), th = double(u_tan_half_fov);
  double x = double(gl_FragCoord.x), y = h - double(gl_FragCoord.y);  // row 0 at the top
  double sx = (2.0 * x / w - 1.0) * th * w / h, sy = (1.0 - 2.0 * y / h) * th;
  dvec3 d = dvec3(u_fwd) + sx * dvec3(u_right) + sy * dvec3(u_up2);
  dvec3 p0 = dvec3(t.corner[0].xyz), e1 = dvec3(t.corner[1].xyz) - p0, e2 = dvec3(t.corner[2].xyz) - p0;
  dvec3 s = dvec3(u_eye) - p0, n = cross(e2, e1);
  double den = dot(d, n);
  if (!(den * den > 1e-12 * dot(d, d) * dot(n, n))) return interpolated;
  double b1 = dot(d, cross(e2, s)) / den, b2 = dot(d, cross(s, e1)) / den;
  dvec3 b = dvec3(1.0 - b1 - b2, b1, b2);
#ifdef SCREEN_SPACE
  dvec3 depth = dvec3(dot(p0 - dvec3(u_eye), dvec3(u_fwd)), dot(dvec3(t.corner[1].xyz) - dvec3(u_eye), dvec3(u_fwd)),
                      dot(dvec3(t.corner[2].xyz) - dvec3(u_eye), dvec3(u_fwd)));
  if (all(greaterThan(depth, dvec3(0.0)))) {
    dvec3 weighted = b * depth;
    b = weighted / (weighted.x + weighted.y + weighted.z);
  }
#endif
  vec2 uv = vec2(dot(b, dvec3(t.corner[0].w, t.corner[1].w, t.corner[2].w)), dot(b, dvec3(t.corner_v.xyz)));
  return all(lessThanEqual(abs(uv - interpolated), tolerance)) ? uv : interpolated;
}
void main() {
  Triangle t = triangles[gl_PrimitiveID];
  vec2 uv = sample_uv(t, v_uv);
  // mirrors the two-sided rule (render.cpp's Shader::shade): gl_FrontFacing is the
  // window-space winding, which is the plane test faces_away() for a pinhole camera
  bool flip = u_two_sided != 0 && !gl_FrontFacing;
  Material m = materials[v_material];
  // the equation with textures (lighting.h): the coefficients at the sample
  bool textured = has_maps(m);
  Material at = textured ? textured_material(m, uv) : m;
  vec3 c;
#if defined(NONE)
  c = at.kd.rgb;
#elif defined(FLAT)
  // mirrors prepass.cpp's flat_pass: once per triangle, at its centroid (a textured
  // material: the unit material's sums per term, modulated per sample)
  vec3 n = flip ? -t.normal.xyz : t.normal.xyz;
  vec3 v = normalize_or(u_eye - t.center.xyz, n, 1e-30);
  if (textured) {
    vec3 a, d, s;
    illuminate_terms(t.center.xyz, n, v, unit_material(m), a, d, s);
    c = modulated(at, a, d, s);
  } else {
    c = illuminate(t.center.xyz, n, v, m);
  }
#elif defined(GOURAUD)
  if (textured) c = flip ? modulated(at, v_back_a, v_back_d, v_back_s) : modulated(at, v_front_a, v_front_d, v_front_s);
  else c = flip ? v_back : v_front;
#else
  // mirrors phong_normal (interpolation.h) and the per-pixel equation
  vec3 n = normalize_or(v_normal, t.normal.xyz, 1e-10);
  if (flip) n = -n;
  vec3 v = normalize_or(u_eye - v_position, n, 1e-30);
  c = illuminate(v_position, n, v, at);
#endif
  o_color = vec4(c, 1.0);
  o_id = uvec2(u_mesh + 1u, uint(gl_PrimitiveID));
}
)GLSL";

// ---- the fixed-function pipeline's id pass (same transform as fixed function) ----

const char* id_vertex = R"GLSL(#version 450 compatibility
void main() { gl_Position = ftransform(); }
)GLSL";
const char* id_fragment = R"GLSL(#version 450 compatibility
uniform uint u_mesh;
layout(location = 1) out uvec2 o_id;
void main() { o_id = uvec2(u_mesh + 1u, uint(gl_PrimitiveID)); }
)GLSL";

// Throws with the info log when `status` (GL_COMPILE_STATUS or GL_LINK_STATUS) of a
// shader or program is false.
template <class GetIv, class GetLog>
void check_status(GLuint object, GLenum status, GetIv get_iv, GetLog get_log, const char* what) {
  GLint ok = 0;
  get_iv(object, status, &ok);
  if (ok) return;
  char log[4096];
  get_log(object, sizeof log, nullptr, log);
  throw std::runtime_error(fmt::format("GLSL {} error: {}", what, log));
}

GLuint compile(GLenum kind, const std::string& source) {
  const GLuint s = glCreateShader(kind);
  const char* text = source.c_str();
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  check_status(s, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, "compile");
  return s;
}

GLuint link(const std::string& vs, const std::string& fs) {
  const GLuint p = glCreateProgram();
  const GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  check_status(p, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, "link");
  return p;
}

std::string shader_program_header(const RenderSettings& settings) {
  std::string h = "#version 450 core\n";
  h += settings.interpolation == Interpolation::screen ? "#define INTERP noperspective\n#define SCREEN_SPACE\n"
                                                        : "#define INTERP smooth\n";
  switch (settings.shading) {
    case ShadingMode::none: h += "#define NONE\n"; break;
    case ShadingMode::flat: h += "#define FLAT\n"; break;
    case ShadingMode::gouraud: h += "#define GOURAUD\n"; break;
    case ShadingMode::phong: h += "#define PHONG\n"; break;
  }
  return h + lighting_glsl;
}

// std430 mirrors of the light and material structs of lighting_glsl.
struct GlLight {
  float position_type[4], to_light[4], axis[4], color[4], attenuation[4], cone[4];
};
struct GlMap {
  int32_t image[4];  // first texel, width, height, clamp; width 0: no map
  float transform[4];
};
struct GlMaterial {
  float ka[4], kd[4], ks[4], ns[4];
  GlMap map_ka, map_kd, map_ks;
};
struct GlTriangle {
  float centroid[4], normal[4], corner[3][4], corner_v[4];
};

GlLight gl_light(const Light& l) {
  const float type = l.type == LightType::point ? 0.0f : (l.type == LightType::directional ? 1.0f : 2.0f);
  return {{l.position.x, l.position.y, l.position.z, type},
          {l.to_light.x, l.to_light.y, l.to_light.z, 0},
          {l.axis.x, l.axis.y, l.axis.z, 0},
          {l.color.r, l.color.g, l.color.b, 0},
          {l.a0, l.a1, l.a2, l.min_distance},
          {l.has_cone ? 1.0f : 0.0f, l.cos_cutoff, l.one_minus_cos_cutoff, l.exponent}};
}
// A map for the shaders: where its texture's texels start in the scene's texel buffer
// (`first`, per texture; -1: not loaded) and its size.
GlMap gl_map(const TextureMap& map, const std::vector<int32_t>& first, const std::vector<LinearTexels>& images) {
  if (!map.present() || map.texture >= first.size() || first[map.texture] < 0) return {{0, 0, 0, 0}, {0, 0, 1, 1}};
  const LinearTexels& t = images[map.texture];
  return {{first[map.texture], t.width, t.height, map.clamp ? 1 : 0},
          {map.offset[0], map.offset[1], map.scale[0], map.scale[1]}};
}
GlMaterial gl_material(const Material& m, const MaterialMaps* maps = nullptr, const std::vector<int32_t>& first = {},
                       const std::vector<LinearTexels>& images = {}) {
  const GlMap none{{0, 0, 0, 0}, {0, 0, 1, 1}};
  return {{m.ka.r, m.ka.g, m.ka.b, 0},
          {m.kd.r, m.kd.g, m.kd.b, 0},
          {m.ks.r, m.ks.g, m.ks.b, 0},
          {m.ns, 0, 0, 0},
          maps ? gl_map(maps->ka, first, images) : none,
          maps ? gl_map(maps->kd, first, images) : none,
          maps ? gl_map(maps->ks, first, images) : none};
}

// The scene's textures for the shaders: every base level, linearised, one after the
// other (texture_sampler.h: the texels the ray caster filters).
struct GlTexels {
  std::vector<LinearTexels> images;
  std::vector<int32_t> first;  // per texture: its first float in `all`
  std::vector<float> all;
  explicit GlTexels(const Scene& scene) {
    for (size_t i = 0; i < scene.textures.size(); ++i) {
      images.push_back(scene.texture_sampler ? scene.texture_sampler->base_level(uint32_t(i)) : LinearTexels{});
      first.push_back(images.back().width > 0 ? int32_t(all.size()) : -1);
      all.insert(all.end(), images.back().rgb.begin(), images.back().rgb.end());
    }
    all.resize(std::max<size_t>(all.size(), 3));
  }
};

// The GL objects for one mesh: vertex attributes, indices, and the per-triangle and
// material buffers the shaders read.
struct GlMesh {
  GLuint vao = 0, positions = 0, normals = 0, materials_of_vertex = 0, indices = 0, triangles = 0, materials = 0,
         uvs = 0;
  GLsizei count = 0;

  // `client_arrays`: also set the fixed-function vertex and normal arrays (a
  // compatibility-profile context only; a core context refuses them).
  GlMesh(const Mesh& m, bool client_arrays, const GlTexels& texels) {
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    auto buffer = [](GLenum target, const void* data, size_t bytes) {
      GLuint b;
      glGenBuffers(1, &b);
      glBindBuffer(target, b);
      glBufferData(target, GLsizeiptr(bytes), data, GL_STATIC_DRAW);
      return b;
    };
    positions = buffer(GL_ARRAY_BUFFER, m.positions.data(), m.positions.size() * sizeof(Vec3));
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    if (client_arrays) glVertexPointer(3, GL_FLOAT, 0, nullptr);
    // A rasterizer draws triangles: the normals averaged with each triangle counted.
    const std::vector<Vec3>& vn = vertex_normals(m, PolygonMode::triangles);
    normals = buffer(GL_ARRAY_BUFFER, vn.data(), vn.size() * sizeof(Vec3));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    if (client_arrays) glNormalPointer(GL_FLOAT, 0, nullptr);
    const std::vector<uint32_t>& vm = m.vertex_materials;
    materials_of_vertex = buffer(GL_ARRAY_BUFFER, vm.data(), vm.size() * sizeof(uint32_t));
    glEnableVertexAttribArray(2);
    glVertexAttribIPointer(2, 1, GL_UNSIGNED_INT, 0, nullptr);
    // The texture coordinates (zero where the mesh carries none).
    std::vector<TexCoord> uv = m.uvs;
    uv.resize(m.positions.size());
    uvs = buffer(GL_ARRAY_BUFFER, uv.data(), uv.size() * sizeof(TexCoord));
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    indices = buffer(GL_ELEMENT_ARRAY_BUFFER, m.triangles.data(), m.triangles.size() * sizeof(Triangle));
    count = GLsizei(3 * m.triangles.size());
    std::vector<GlTriangle> tris(m.triangles.size());
    for (size_t t = 0; t < tris.size(); ++t) {
      const Triangle& tri = m.triangles[t];
      const Vec3 c = centroid(m.positions[tri.v[0]], m.positions[tri.v[1]], m.positions[tri.v[2]]);
      const Vec3 n = m.face_normals[t];
      tris[t] = {{c.x, c.y, c.z, 0}, {n.x, n.y, n.z, 0}, {}, {}};
      for (int k = 0; k < 3; ++k) {  // for sample_uv
        const Vec3 p = m.positions[tri.v[k]];
        const TexCoord tc = uv[tri.v[k]];
        tris[t].corner[k][0] = p.x, tris[t].corner[k][1] = p.y, tris[t].corner[k][2] = p.z, tris[t].corner[k][3] = tc.u;
        tris[t].corner_v[k] = tc.v;
      }
    }
    triangles = buffer(GL_SHADER_STORAGE_BUFFER, tris.data(), tris.size() * sizeof(GlTriangle));
    std::vector<GlMaterial> mats;
    for (size_t i = 0; i < m.materials.size(); ++i)
      mats.push_back(gl_material(m.materials[i], m.textured ? m.maps_of(uint32_t(i)) : nullptr, texels.first, texels.images));
    materials = buffer(GL_SHADER_STORAGE_BUFFER, mats.data(), mats.size() * sizeof(GlMaterial));
  }
  ~GlMesh() {
    const GLuint b[] = {positions, normals, materials_of_vertex, indices, triangles, materials, uvs};
    glDeleteBuffers(7, b);
    glDeleteVertexArrays(1, &vao);
  }
};

// An RGBA32F + RG32UI framebuffer with a 32-bit float depth buffer, and a second one
// over the same colour and depth buffers without the integer attachment: Mesa refuses
// fixed-function drawing into a framebuffer that has one.
struct GlTarget {
  GLuint fbo = 0, color_only = 0, color = 0, id = 0, depth = 0;
  int w, h;
  GlTarget(int width, int height) : w(width), h(height) {
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    auto storage = [&](GLuint& r, GLenum format, GLenum attachment) {
      glGenRenderbuffers(1, &r);
      glBindRenderbuffer(GL_RENDERBUFFER, r);
      glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, r);
    };
    storage(color, GL_RGBA32F, GL_COLOR_ATTACHMENT0);
    storage(id, GL_RG32UI, GL_COLOR_ATTACHMENT1);
    storage(depth, GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("OpenGL: the RGBA32F / DEPTH32F framebuffer is incomplete");
    glGenFramebuffers(1, &color_only);
    glBindFramebuffer(GL_FRAMEBUFFER, color_only);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glViewport(0, 0, w, h);
    const GLenum both[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, both);
    const float zero[4] = {0, 0, 0, 0};
    const GLuint none[4] = {0, 0, 0, 0};
    glClearBufferfv(GL_COLOR, 0, zero);
    glClearBufferuiv(GL_COLOR, 1, none);
    glClearDepth(1.0);
    glClear(GL_DEPTH_BUFFER_BIT);
  }
  ~GlTarget() {
    const GLuint r[] = {color, id, depth};
    glDeleteRenderbuffers(3, r);
    glDeleteFramebuffers(1, &fbo);
    glDeleteFramebuffers(1, &color_only);
  }
  // Reads both attachments back, flipping rows (OpenGL's row 0 is the bottom).
  void read(RasterFrame& out) const {
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    std::vector<float> rgba(size_t(w) * h * 4);
    std::vector<uint32_t> ids(size_t(w) * h * 2);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, rgba.data());
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glReadPixels(0, 0, w, h, GL_RG_INTEGER, GL_UNSIGNED_INT, ids.data());
    out.image = Framebuffer(w, h, AovSet{});
    out.mesh.assign(size_t(w) * h, 0);
    out.triangle.assign(size_t(w) * h, 0);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const size_t src = size_t(h - 1 - y) * w + x, dst = size_t(y) * w + x;
        for (int c = 0; c < 4; ++c) out.image.rgba[4 * dst + c] = rgba[4 * src + c];
        out.mesh[dst] = ids[2 * src];
        out.triangle[dst] = ids[2 * src + 1];
      }
  }
};

void set_lights_and_camera(GLuint program, const Scene& scene, const RenderSettings& settings, const Camera& camera,
                           const GlMatrices& mx) {
  glUniformMatrix4fv(glGetUniformLocation(program, "u_projection"), 1, GL_FALSE, mx.projection);
  glUniformMatrix4fv(glGetUniformLocation(program, "u_view"), 1, GL_FALSE, mx.view);
  const Vec3 e = camera.eye;
  glUniform3f(glGetUniformLocation(program, "u_eye"), e.x, e.y, e.z);
  auto axis = [&](const char* name, Vec3 a) { glUniform3f(glGetUniformLocation(program, name), a.x, a.y, a.z); };
  axis("u_fwd", camera.fwd);
  axis("u_right", camera.right);
  axis("u_up2", camera.up2);
  glUniform1f(glGetUniformLocation(program, "u_tan_half_fov"), camera.tan_half_fov);
  glUniform2f(glGetUniformLocation(program, "u_size"), float(camera.width), float(camera.height));
  glUniform3f(glGetUniformLocation(program, "u_ambient"), scene.ambient.r, scene.ambient.g, scene.ambient.b);
  glUniform1i(glGetUniformLocation(program, "u_blinn"), settings.specular_model == SpecularModel::blinn);
  glUniform1i(glGetUniformLocation(program, "u_two_sided"), settings.two_sided);
  glUniform1i(glGetUniformLocation(program, "u_light_count"), int(scene.lights.size()));
}

}  // namespace

GlMatrices gl_matrices(const Scene& scene, const Camera& c) {
  // Near and far from the scene's bounds: the view depths of every vertex, with 1%
  // margins; near at least 1e-6 of far, so that a 32-bit float depth buffer keeps
  // about 1e-7 of relative depth resolution across the range.
  double lo = 1e300, hi = 0;
  for (const Mesh& m : scene.meshes)
    for (const Vec3& p : m.positions) {
      const double d = c.view_depth(p);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
  GlMatrices mx{};
  mx.far_plane = float(std::max(hi, 1e-30) * 1.01);
  mx.near_plane = float(std::max(lo * 0.99, double(mx.far_plane) * 1e-6));
  // gluPerspective(fov_y, W / H, near, far)
  const double f = 1.0 / double(c.tan_half_fov), aspect = double(c.width) / c.height;
  const double n = mx.near_plane, fa = mx.far_plane;
  float* P = mx.projection;
  std::fill(P, P + 16, 0.0f);
  P[0] = float(f / aspect);
  P[5] = float(f);
  P[10] = float((fa + n) / (n - fa));
  P[11] = -1;
  P[14] = float(2 * fa * n / (n - fa));
  // gluLookAt: rows right, up2, -fwd; translation -R eye.
  const Vec3 rows[3] = {c.right, c.up2, -c.fwd};
  float* V = mx.view;
  std::fill(V, V + 16, 0.0f);
  for (int r = 0; r < 3; ++r) {
    V[0 * 4 + r] = rows[r].x;
    V[1 * 4 + r] = rows[r].y;
    V[2 * 4 + r] = rows[r].z;
    V[3 * 4 + r] = -dot(rows[r], c.eye);
  }
  V[15] = 1;
  return mx;
}

struct Rasterizer::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext core = EGL_NO_CONTEXT, compat = EGL_NO_CONTEXT;
};

Rasterizer::Rasterizer() : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  // libepoxy aborts the process (SIGABRT) when a function has no provider: without
  // libEGL, or with glvnd's libEGL and no vendor library (then its client extensions
  // lack EGL_EXT_platform_base). So both are asked for first, and missing, said.
  void* egl = ::dlopen("libEGL.so.1", RTLD_LAZY | RTLD_LOCAL);
  if (!egl) throw std::runtime_error("EGL: libEGL.so.1 cannot be loaded (install libegl1 and libegl-mesa0)");
  ::dlclose(egl);
  for (const char* ext : {"EGL_EXT_platform_base", "EGL_MESA_platform_surfaceless"})
    if (!epoxy_has_egl_extension(EGL_NO_DISPLAY, ext))
      throw std::runtime_error(fmt::format(
          "EGL: no {} (no EGL vendor library was found: install libegl-mesa0, or check "
          "__EGL_VENDOR_LIBRARY_DIRS / __EGL_VENDOR_LIBRARY_FILENAMES)", ext));
  d.display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  EGLint major = 0, minor = 0;
  if (d.display == EGL_NO_DISPLAY || !eglInitialize(d.display, &major, &minor))
    throw std::runtime_error("EGL: no surfaceless display (install libegl-mesa0 and libgl1-mesa-dri)");
  if (!eglBindAPI(EGL_OPENGL_API)) throw std::runtime_error("EGL: no desktop OpenGL");
  const EGLint core_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  d.core = eglCreateContext(d.display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, core_attributes);
  if (d.core == EGL_NO_CONTEXT) throw std::runtime_error("EGL: cannot create an OpenGL 4.5 core context");
  const EGLint compat_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                      EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT, EGL_NONE};
  d.compat = eglCreateContext(d.display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, compat_attributes);
}

Rasterizer::~Rasterizer() {
  Impl& d = *impl_;
  eglMakeCurrent(d.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (d.core != EGL_NO_CONTEXT) eglDestroyContext(d.display, d.core);
  if (d.compat != EGL_NO_CONTEXT) eglDestroyContext(d.display, d.compat);
  // No eglTerminate: the surfaceless display stays initialised for the life of the
  // process (a later Rasterizer's eglInitialize finds it so, which EGL allows). Mesa
  // unloads its driver on eglTerminate, and the sanitizer build then reported as leaked
  // the 112 bytes of type data UBSan keeps for the unloaded driver's code.
}

std::string Rasterizer::renderer() const {
  eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->core);
  return reinterpret_cast<const char*>(glGetString(GL_RENDERER));
}

std::optional<std::string> Rasterizer::fixed_function_limits(const Scene& scene) {
  if (scene.lights.size() > 8) return fmt::format("{} lights (OpenGL has 8)", scene.lights.size());
  for (const Mesh& m : scene.meshes)
    for (const Material& mat : m.materials)
      if (mat.ns > 128) return fmt::format("shininess {} (OpenGL's GL_SHININESS is at most 128)", mat.ns);
  for (const Mesh& m : scene.meshes)
    if (m.textured) return std::string("texture maps (the fixed-function comparison binds no textures)");
  for (const Light& l : scene.lights)
    if (l.type == LightType::spot && l.exponent > 128)
      return fmt::format("spot exponent {} (OpenGL's GL_SPOT_EXPONENT is at most 128)", l.exponent);
  for (const Light& l : scene.lights)
    if (l.type == LightType::spot && l.cutoff_deg > 90 && l.cutoff_deg < 180)
      return fmt::format("spot cutoff {} degrees (OpenGL's GL_SPOT_CUTOFF is in [0, 90] or 180)", l.cutoff_deg);
  return std::nullopt;
}

namespace {

using Meshes = std::vector<std::unique_ptr<GlMesh>>;

// A shader storage buffer at `binding`, filled once.
GLuint storage_buffer(GLuint binding, const void* data, size_t bytes) {
  GLuint b;
  glGenBuffers(1, &b);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, b);
  glBufferData(GL_SHADER_STORAGE_BUFFER, GLsizeiptr(bytes), data, GL_STATIC_DRAW);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, binding, b);
  return b;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Our pipeline: the GLSL mirror of lighting.h, one draw per mesh (its materials and
// triangles bound as storage buffers).
void draw_with_shaders(const Scene& scene, const RenderSettings& settings, const Camera& camera, const GlMatrices& mx,
                       const Meshes& meshes) {
  const std::string header = shader_program_header(settings);
  const GLuint program = link(header + vertex_main, header + fragment_main);
  glUseProgram(program);
  set_lights_and_camera(program, scene, settings, camera, mx);
  for (size_t i = 0; i < meshes.size(); ++i) {
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, meshes[i]->materials);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, meshes[i]->triangles);
    glUniform1ui(glGetUniformLocation(program, "u_mesh"), GLuint(i));
    glBindVertexArray(meshes[i]->vao);
    glDrawElements(GL_TRIANGLES, meshes[i]->count, GL_UNSIGNED_INT, nullptr);
  }
  glFinish();
  glDeleteProgram(program);
}

// Mesa's fixed-function lights: OpenGL's defaults restored first (the context is reused
// from frame to frame), then one GL light per scene light, given in world space.
void set_fixed_function_lights(const Scene& scene, const RenderSettings& settings, const GlMatrices& mx) {
  glMatrixMode(GL_PROJECTION);
  glLoadMatrixf(mx.projection);
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixf(mx.view);
  glEnable(GL_LIGHTING);
  glEnable(GL_NORMALIZE);
  glShadeModel(GL_SMOOTH);
  const float ambient[4] = {scene.ambient.r, scene.ambient.g, scene.ambient.b, 1};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, settings.two_sided ? GL_TRUE : GL_FALSE);
  glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SINGLE_COLOR);
  const float default_spot[3] = {0, 0, -1};
  for (GLenum i = 0; i < 8; ++i) {
    glDisable(GL_LIGHT0 + i);
    glLightf(GL_LIGHT0 + i, GL_SPOT_CUTOFF, 180);
    glLightf(GL_LIGHT0 + i, GL_SPOT_EXPONENT, 0);
    glLightfv(GL_LIGHT0 + i, GL_SPOT_DIRECTION, default_spot);
    glLightf(GL_LIGHT0 + i, GL_CONSTANT_ATTENUATION, 1);
    glLightf(GL_LIGHT0 + i, GL_LINEAR_ATTENUATION, 0);
    glLightf(GL_LIGHT0 + i, GL_QUADRATIC_ATTENUATION, 0);
  }
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& l = scene.lights[i];
    const GLenum id = GLenum(GL_LIGHT0 + i);
    glEnable(id);
    const float black[4] = {0, 0, 0, 1}, color[4] = {l.color.r, l.color.g, l.color.b, 1};
    glLightfv(id, GL_AMBIENT, black);
    glLightfv(id, GL_DIFFUSE, color);
    glLightfv(id, GL_SPECULAR, color);
    if (l.type == LightType::directional) {
      const float p[4] = {l.to_light.x, l.to_light.y, l.to_light.z, 0};
      glLightfv(id, GL_POSITION, p);
    } else {
      const float p[4] = {l.position.x, l.position.y, l.position.z, 1};
      glLightfv(id, GL_POSITION, p);
      glLightf(id, GL_CONSTANT_ATTENUATION, l.a0);
      glLightf(id, GL_LINEAR_ATTENUATION, l.a1);
      glLightf(id, GL_QUADRATIC_ATTENUATION, l.a2);
    }
    if (l.type == LightType::spot && l.has_cone) {
      const float axis[3] = {l.axis.x, l.axis.y, l.axis.z};
      glLightfv(id, GL_SPOT_DIRECTION, axis);
      glLightf(id, GL_SPOT_CUTOFF, l.cutoff_deg);
      glLightf(id, GL_SPOT_EXPONENT, l.exponent);
    }
  }
}

// Each mesh drawn one material at a time: fixed function has one current material.
void draw_fixed_function(const Scene& scene, const Meshes& meshes) {
  for (size_t i = 0; i < meshes.size(); ++i) {
    const Mesh& m = scene.meshes[i];
    glBindVertexArray(meshes[i]->vao);
    glEnableClientState(GL_VERTEX_ARRAY);
    glEnableClientState(GL_NORMAL_ARRAY);
    for (uint32_t mat = 0; mat < m.materials.size(); ++mat) {
      std::vector<uint32_t> indices;
      for (size_t t = 0; t < m.triangles.size(); ++t)
        if (m.material_ids[t] == mat) indices.insert(indices.end(), m.triangles[t].v, m.triangles[t].v + 3);
      if (indices.empty()) continue;
      const Material& mm = m.materials[mat];
      const float ka[4] = {mm.ka.r, mm.ka.g, mm.ka.b, 1}, kd[4] = {mm.kd.r, mm.kd.g, mm.kd.b, 1},
                  ks[4] = {mm.ks.r, mm.ks.g, mm.ks.b, 1}, none[4] = {0, 0, 0, 1};
      glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, ka);
      glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, kd);
      glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, ks);
      glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, none);
      glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, mm.ns);
      GLuint ib;
      glGenBuffers(1, &ib);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ib);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * 4), indices.data(), GL_STREAM_DRAW);
      glDrawElements(GL_TRIANGLES, GLsizei(indices.size()), GL_UNSIGNED_INT, nullptr);
      glDeleteBuffers(1, &ib);
    }
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, meshes[i]->indices);
  }
  glFinish();
}

// The id pass after fixed function (not timed): ftransform() is invariant with fixed
// function, so the same fragments pass the depth test again and write their ids.
void draw_ids(const Meshes& meshes, const GlTarget& target) {
  glDisable(GL_LIGHTING);
  const GLuint ids = link(id_vertex, id_fragment);
  glUseProgram(ids);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_FALSE);
  glBindFramebuffer(GL_FRAMEBUFFER, target.fbo);
  const GLenum second[] = {GL_NONE, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, second);
  for (size_t i = 0; i < meshes.size(); ++i) {
    glUniform1ui(glGetUniformLocation(ids, "u_mesh"), GLuint(i));
    glBindVertexArray(meshes[i]->vao);
    glDrawElements(GL_TRIANGLES, meshes[i]->count, GL_UNSIGNED_INT, nullptr);
  }
  glFinish();
  glDeleteProgram(ids);
  glUseProgram(0);
  glDepthMask(GL_TRUE);
}

// A context made current, with no error left behind that is not ours.
void make_current(EGLDisplay display, EGLContext context) {
  if (context == EGL_NO_CONTEXT) throw std::runtime_error("EGL: no compatibility-profile context");
  eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context);
  // Making a fresh context current can leave an error behind (seen with Mesa 22.3 and libepoxy).
  while (glGetError() != GL_NO_ERROR) {
  }
}

}  // namespace

// The phases: the context, the scene's buffers (meshes, linearised texels, lights) and
// the depth state; the timed draw in one pipeline; the read-back of colour and ids.
RasterFrame Rasterizer::render(const Scene& scene, const RenderSettings& settings, RasterPipeline pipeline) {
  const bool fixed = pipeline == RasterPipeline::fixed_function;
  if (fixed)
    if (auto why = fixed_function_limits(scene)) throw std::runtime_error("fixed function: " + *why);
  make_current(impl_->display, fixed ? impl_->compat : impl_->core);
  const Camera camera = Camera::from(settings.camera, scene.origin);
  const GlMatrices mx = gl_matrices(scene, camera);
  RasterFrame frame;
  {
    GlTarget target(camera.width, camera.height);
    const GlTexels texels(scene);
    Meshes meshes;
    for (const Mesh& m : scene.meshes) meshes.push_back(std::make_unique<GlMesh>(m, fixed, texels));
    const GLuint texel_buffer = storage_buffer(3, texels.all.data(), texels.all.size() * sizeof(float));
    std::vector<GlLight> lights;
    for (const Light& l : scene.lights) lights.push_back(gl_light(l));
    lights.resize(std::max<size_t>(lights.size(), 1));
    const GLuint light_buffer = storage_buffer(0, lights.data(), lights.size() * sizeof(GlLight));
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    glDisable(GL_DITHER);
    glFinish();
    const auto t0 = std::chrono::steady_clock::now();
    if (!fixed) {
      draw_with_shaders(scene, settings, camera, mx, meshes);
      frame.ms = ms_since(t0);
    } else {
      // Mesa's own lighting: the equation is its code, not ours. Blinn specular, local
      // viewer, the two-sided model, spot cutoff and exponent, three attenuation terms.
      glBindFramebuffer(GL_FRAMEBUFFER, target.color_only);
      glClampColor(GL_CLAMP_VERTEX_COLOR, GL_FALSE);  // HDR: no clamping anywhere
      glClampColor(GL_CLAMP_FRAGMENT_COLOR, GL_FALSE);
      glClampColor(GL_CLAMP_READ_COLOR, GL_FALSE);
      set_fixed_function_lights(scene, settings, mx);
      draw_fixed_function(scene, meshes);
      frame.ms = ms_since(t0);
      draw_ids(meshes, target);
    }
    target.read(frame);
    glDeleteBuffers(1, &light_buffer);
    glDeleteBuffers(1, &texel_buffer);
    meshes.clear();
  }
  const GLenum err = glGetError();
  if (err != GL_NO_ERROR) throw std::runtime_error(fmt::format("OpenGL error 0x{:x}", unsigned(err)));
  return frame;
}

}  // namespace shadecast
