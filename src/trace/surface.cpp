#include "shadecast/trace/surface.h"

#include <array>
#include <cmath>
#include <utility>
#include <vector>


namespace shadecast {
namespace {

// A polygon's corners projected for one camera: x / w, y / w in the camera's frame and
// the view depth w, in double. Pixel coordinates up to a scale and offset per axis,
// which the rule does not see (scanline.h).
struct ProjectedPolygon {
  uint64_t frame = 0;  // SurfaceContext::frame: 0 is no frame's
  const Mesh* mesh = nullptr;
  uint32_t polygon = no_index;
  std::vector<ScreenPoint> screen;
  std::vector<double> depth;
  bool behind = false;  // some corner at or behind the eye
  ScanlineEdges edges;  // large polygons only

  bool is(uint64_t f, const Mesh& m, uint32_t p) const { return frame == f && mesh == &m && polygon == p; }
};

double along(DVec3 v, Vec3 axis) { return v.x * axis.x + v.y * axis.y + v.z * axis.z; }

void project(ProjectedPolygon& out, uint64_t frame, const Mesh& mesh, uint32_t polygon, const Camera& cam) {
  const uint32_t* corners = mesh.polygons.corners_of(polygon);
  const uint32_t n = mesh.polygons.corner_count(polygon);
  out.mesh = &mesh;
  out.polygon = polygon;
  out.frame = frame;
  out.screen.resize(n);
  out.depth.resize(n);
  out.behind = false;
  for (uint32_t i = 0; i < n && !out.behind; ++i) {
    const DVec3 v = to_double(mesh.positions[corners[i]]) - to_double(cam.eye);
    out.depth[i] = along(v, cam.fwd);
    out.behind = !(out.depth[i] > 0);
    out.screen[i] = {along(v, cam.right) / out.depth[i], along(v, cam.up2) / out.depth[i]};
  }
  // Bucketing costs O(n) once; the plain loop O(n) per sample. Worth it from a few dozen
  // corners (a quad or hexagon, the common polygon, skips it).
  constexpr uint32_t bucket_from = 32;
  out.edges = !out.behind && n >= bucket_from ? bucket_edges(out.screen.data(), n) : ScanlineEdges{};
}

}  // namespace

size_t polygon_weights(const SurfaceContext& c, const Mesh& mesh, uint32_t polygon, Vec3 dir, CornerWeight* out) {
  // Per thread: the last few polygons' projections (hits come in runs over a polygon,
  // and alternate between two at a shared edge), and the crossings grown to the largest
  // polygon seen, so that no hit allocates. Only a speed-up: the weights
  // are computed from the same numbers whichever entry holds them.
  thread_local std::array<ProjectedPolygon, 4> recent;
  thread_local size_t next = 0;
  thread_local std::vector<ScanlineCrossing> crossings;
  ProjectedPolygon* p = nullptr;
  for (ProjectedPolygon& r : recent)
    if (r.is(c.frame, mesh, polygon)) p = &r;
  if (!p) {
    p = &recent[next];
    next = (next + 1) % recent.size();
    project(*p, c.frame, mesh, polygon, c.camera);
  }
  if (p->behind) return 0;
  const size_t n = p->screen.size();
  // Without buckets each sample walks every edge: a face of 4.2M corners `1 2 3 1 2 3 ...`
  // (every edge spans the face, so bucketing does not pay) ran for minutes. Past
  // unbucketed_most corners such a face is shaded by its triangles' own barycentrics, as
  // a face with a corner behind the eye is (docs/numerics.md, "Hostile input").
  constexpr size_t unbucketed_most = 1024;
  if (n > unbucketed_most && p->edges.start.empty()) return 0;
  if (crossings.size() < n) crossings.resize(n);
  const DVec3 d = to_double(dir);
  const double dw = along(d, c.camera.fwd);
  if (!(dw > 0)) return 0;
  const ScreenPoint sample{along(d, c.camera.right) / dw, along(d, c.camera.up2) / dw};
  const size_t count = scanline_weights(p->screen.data(), n, sample, out, crossings.data(),
                                        p->edges.start.empty() ? nullptr : &p->edges);
  if (!c.screen_space) perspective_weights(p->depth.data(), out, count);
  return count;
}

}  // namespace shadecast

namespace shadecast {
namespace {

TexCoord uv_of(const Mesh& mesh, uint32_t v) { return mesh.uvs.empty() ? TexCoord{} : mesh.uvs[v]; }

double ddot(DVec3 a, DVec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
DVec3 operator*(double s, DVec3 a) { return {s * a.x, s * a.y, s * a.z}; }

// The barycentrics of the triangle's point seen through the sample position (x, y) in
// pixels, in double: the ray of camera.h's formula (unnormalised), met with the
// triangle's plane (Moller and Trumbore 1997), made screen-space where the frame says so
// (interpolation.h, to_screen_space). Why not Embree's: on the base level (validate's
// bilinear) a map minified to 17 texels a pixel turns the float rounding of the ray
// and of its barycentrics (2e-5 pixel, 1e-6 in v) into 2e-4 of colour; from the sample
// position in double, the OpenGL validation's fragment shader computes the same (u, v)
// (validate/raster.cpp, sample_uv) to 1e-15 instead. False where the ray is parallel to
// the plane (Embree's barycentrics are used then).
bool sample_barycentrics(const Camera& cam, bool screen_space, const Vec3* p, double x, double y, double* b) {
  const double w = cam.width, h = cam.height, th = cam.tan_half_fov;
  const double sx = (2 * x / w - 1) * th * w / h, sy = (1 - 2 * y / h) * th;
  const DVec3 d = to_double(cam.fwd) + sx * to_double(cam.right) + sy * to_double(cam.up2);
  const DVec3 p0 = to_double(p[0]), e1 = to_double(p[1]) - p0, e2 = to_double(p[2]) - p0;
  const DVec3 q = cross(d, e2);
  const double det = ddot(e1, q);
  if (!(std::fabs(det) > 0)) return false;
  const DVec3 s = to_double(cam.eye) - p0;
  const double b1 = ddot(s, q) / det, b2 = ddot(d, cross(s, e1)) / det;
  b[0] = 1 - b1 - b2, b[1] = b1, b[2] = b2;
  if (!screen_space) return std::isfinite(b1) && std::isfinite(b2);
  double sw[3], sum = 0;
  for (int i = 0; i < 3; ++i) {
    const double depth = ddot(to_double(p[i]) - to_double(cam.eye), to_double(cam.fwd));
    if (!(depth > 0)) return std::isfinite(b1) && std::isfinite(b2);  // as to_screen_space
    sw[i] = b[i] * depth;
    sum += sw[i];
  }
  for (int i = 0; i < 3; ++i) b[i] = sw[i] / sum;
  return std::isfinite(b[0]) && std::isfinite(b[1]) && std::isfinite(b[2]);
}

// How (u, v) changes over the hit triangle's plane when the point moves by dp (in the
// plane): with e1 = p1 - p0, e2 = p2 - p0, n = e1 x e2, the barycentrics of the move
// are b1 = ((dp x e2) . n) / |n|^2, b2 = ((e1 x dp) . n) / |n|^2.
std::pair<float, float> uv_change(Vec3 e1, Vec3 e2, Vec3 n, float inv_n2, TexCoord du1, TexCoord du2, Vec3 dp) {
  const float b1 = dot(cross(dp, e2), n) * inv_n2, b2 = dot(cross(e1, dp), n) * inv_n2;
  return {b1 * du1.u + b2 * du2.u, b1 * du1.v + b2 * du2.v};
}

}  // namespace

void texture_coordinates(const SurfaceContext& c, const Mesh& mesh, const Hit& h, Vec3 dir, TexturedHit& out) {
  const Triangle& tri = mesh.triangles[h.prim];
  const TexCoord t0 = uv_of(mesh, tri.v[0]), t1 = uv_of(mesh, tri.v[1]), t2 = uv_of(mesh, tri.v[2]);
  const uint32_t polygon = shading_polygon(mesh, h.prim, c.polygons);
  const Vec3 positions[3] = {mesh.positions[tri.v[0]], mesh.positions[tri.v[1]], mesh.positions[tri.v[2]]};
  CornerWeight weights[4];
  const size_t n = polygon != no_index ? polygon_weights(c, mesh, polygon, dir, weights) : 0;
  if (n > 0) {
    const uint32_t* corners = mesh.polygons.corners_of(polygon);
    TexCoord uv{0, 0};
    for (size_t i = 0; i < n; ++i) {
      const TexCoord ci = uv_of(mesh, corners[weights[i].corner]);
      uv.u += float(weights[i].weight) * ci.u;
      uv.v += float(weights[i].weight) * ci.v;
    }
    out.uv = uv;
  } else if (double w[3]; sample_barycentrics(c.camera, c.screen_space, positions, out.sample_x, out.sample_y, w)) {
    out.uv = {float(w[0] * t0.u + w[1] * t1.u + w[2] * t2.u), float(w[0] * t0.v + w[1] * t1.v + w[2] * t2.v)};
  } else {
    const Vec3 p0 = mesh.positions[tri.v[0]];
    Barycentrics b = from_hit_uv(h.u, h.v);
    if (c.screen_space)
      b = to_screen_space(b, c.camera.view_depth(p0), c.camera.view_depth(mesh.positions[tri.v[1]]),
                          c.camera.view_depth(mesh.positions[tri.v[2]]));
    out.uv = {b.b0 * t0.u + b.b1 * t1.u + b.b2 * t2.u, b.b0 * t0.v + b.b1 * t1.v + b.b2 * t2.v};
  }
  // The footprint: the neighbouring samples' rays, eye + s (D + step), D = dir / (dir .
  // fwd) the unnormalised direction, met with the plane through the hit P with normal
  // ng; their (u, v) minus P's. Grazing rays (the plane nearly along them) give no
  // footprint rather than an infinite one.
  const Vec3 p0 = mesh.positions[tri.v[0]];
  const Vec3 e1 = mesh.positions[tri.v[1]] - p0, e2 = mesh.positions[tri.v[2]] - p0;
  const Vec3 ng = cross(e1, e2);
  const float n2 = dot(ng, ng);
  out.footprint = {};
  const float along = dot(dir, c.camera.fwd);
  if (!(n2 > 0) || !(along > 0)) return;
  const Vec3 eye = c.camera.eye, d = (1.0f / along) * dir;
  const Vec3 hit = eye + h.t * dir;
  const float height = dot(hit - eye, ng);
  const TexCoord du1{t1.u - t0.u, t1.v - t0.v}, du2{t2.u - t0.u, t2.v - t0.v};
  auto change = [&](Vec3 step, float& ds, float& dt) {
    const Vec3 next = d + c.sample_spacing * step;
    const float denom = dot(next, ng);
    const float s = height / denom;
    const Vec3 dp = (eye + s * next) - hit;
    if (!(std::fabs(denom) > 1e-6f * std::sqrt(n2) * length(next)) || !std::isfinite(s)) return;
    const auto [a, b] = uv_change(e1, e2, ng, 1.0f / n2, du1, du2, dp);
    if (std::isfinite(a) && std::isfinite(b)) ds = a, dt = b;
  };
  change(c.camera.direction_step_x(), out.footprint.dsdx, out.footprint.dtdx);
  change(c.camera.direction_step_y(), out.footprint.dsdy, out.footprint.dtdy);
}

}  // namespace shadecast
