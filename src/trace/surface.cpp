#include "shadecast/trace/surface.h"

#include <array>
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
