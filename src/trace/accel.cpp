// SPDX-License-Identifier: Apache-2.0
#include "trace/accel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <embree3/rtcore.h>
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "trace/exact_hit.h"

namespace shadecast {

namespace {

// Owners of Embree's reference-counted handles: a constructor that throws halfway
// releases what it made.
struct ReleaseDevice {
  void operator()(RTCDevice d) const { rtcReleaseDevice(d); }
};
struct ReleaseScene {
  void operator()(RTCScene s) const { rtcReleaseScene(s); }
};
struct ReleaseGeometry {
  void operator()(RTCGeometry g) const { rtcReleaseGeometry(g); }
};
using Device = std::unique_ptr<RTCDeviceTy, ReleaseDevice>;
using SceneHandle = std::unique_ptr<RTCSceneTy, ReleaseScene>;
using Geometry = std::unique_ptr<RTCGeometryTy, ReleaseGeometry>;

// Embree reports an error through this callback, then returns an error code that
// check() reads; the message is kept so the exception can say what Embree said (as
// Embree's tutorials' errorFunction prints it).
void keep_message(void* user, RTCError, const char* message) {
  if (message) *static_cast<std::string*>(user) = message;
}

// A ray near an edge (edge_band): the triangles around its hit point, each met in double;
// the one that holds the point deepest wins, whichever Embree reported.
struct EdgeTie {
  const Scene& scene;
  uint32_t sphere_geom;
  Vec3 origin, dir;
  double t;  // the reported triangle's, in double
  // The best so far: the largest RayPlanePoint::inside(), then the lowest (geom, prim).
  double inside;
  uint32_t geom, prim;
};

bool consider_candidate(RTCPointQueryFunctionArguments* args) {
  EdgeTie& tie = *static_cast<EdgeTie*>(args->userPtr);
  if (args->geomID == tie.sphere_geom) return false;
  const Mesh& m = tie.scene.meshes[args->geomID];
  const Triangle& tri = m.triangles[args->primID];
  const RayPlanePoint r =
      ray_plane_point(tie.origin, tie.dir, m.positions[tri.v[0]], m.positions[tri.v[1]], m.positions[tri.v[2]]);
  // The same surface point (a triangle farther along the ray, or nearer, is not a tie).
  if (!r.valid || !(std::fabs(r.t - tie.t) <= 1e-5 * tie.t)) return false;
  const double inside = r.inside();
  if (inside > tie.inside ||
      (inside == tie.inside && (args->geomID < tie.geom || (args->geomID == tie.geom && args->primID < tie.prim)))) {
    tie.inside = inside;
    tie.geom = args->geomID;
    tie.prim = args->primID;
  }
  return false;  // the query's radius is left as it is
}

}  // namespace

struct Accel::Impl {
  std::string last_error;  // before the device: its callback writes here
  Device device;
  SceneHandle scene;
  std::vector<float> spheres;  // x, y, z, r per sphere (RTC_FORMAT_FLOAT4)

  void check(const char* what) {
    const RTCError e = rtcGetDeviceError(device.get());
    if (e != RTC_ERROR_NONE)
      throw std::runtime_error(fmt::format("Embree: {} failed (error {}{}{})", what, int(e),
                                           last_error.empty() ? "" : ": ", last_error));
  }
};

// The first triangle (in order) that indexes past the mesh's vertices, or the triangle
// count: checked in parallel, as Embree's build runs (a serial pass over a 1M-triangle
// mesh's 12 MB of indices is a few percent of its fast build: bench/targets --bvh).
static size_t first_bad_triangle(const Mesh& m) {
  const size_t n = m.triangles.size(), vertices = m.positions.size();
  return tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, n), n,
      [&](const tbb::blocked_range<size_t>& r, size_t first) {
        for (size_t t = r.begin(); t < r.end() && t < first; ++t)
          for (uint32_t v : m.triangles[t].v)
            if (v >= vertices) return t;
        return first;
      },
      [](size_t a, size_t b) { return std::min(a, b); });
}

Accel::Accel(const Scene& scene, BuildQuality quality, CpuTarget target, HitValues values)
    : impl_(std::make_unique<Impl>()),
      scene_(scene),
      target_(target),
      hit_values_(values),
      ray_plane_(ray_plane_kernel(target.kernels)) {
  Impl& d = *impl_;
  // A pinned ISA is Embree's `isa=` device config (rtcNewDevice(3)); otherwise Embree
  // picks the highest its build and the CPU have, which cpu_target.h's native_isa() names.
  const std::string config = target.pinned ? fmt::format("isa={}", to_string(target.embree)) : std::string();
  d.device.reset(rtcNewDevice(config.empty() ? nullptr : config.c_str()));
  if (!d.device) throw std::runtime_error("Embree: cannot create a device (unsupported CPU?)");
  rtcSetDeviceErrorFunction(d.device.get(), keep_message, &d.last_error);
  d.scene.reset(rtcNewScene(d.device.get()));
  d.check("creating the scene");
  // Watertight triangle tests: with Embree's default test a few primary rays slip
  // between adjacent triangles of a closed mesh and shade its inside (5 of 8.3 million
  // rays on a 2M-triangle sphere at 1920x1080, 2x2; each a wrong pixel up to 0.8 off,
  // bench/error_vs_time shows them). RTC_SCENE_FLAG_ROBUST removes them all for +4.6%
  // trace + shade time on that frame (266 -> 278 ms, one run on this project's 2-core
  // machine): correctness first.
  rtcSetSceneFlags(d.scene.get(), RTC_SCENE_FLAG_ROBUST);
  const RTCBuildQuality build = quality == BuildQuality::fast ? RTC_BUILD_QUALITY_LOW : RTC_BUILD_QUALITY_MEDIUM;
  rtcSetSceneBuildQuality(d.scene.get(), build);

  unsigned id = 0;
  for (const Mesh& m : scene.meshes) {
    const size_t t = first_bad_triangle(m);
    if (t < m.triangles.size())
      for (uint32_t v : m.triangles[t].v)
        if (v >= m.positions.size())
          throw std::invalid_argument(fmt::format("Accel: {}: triangle {} uses vertex {} of {}", m.source, t, v,
                                                  m.positions.size()));
    const Geometry g(rtcNewGeometry(d.device.get(), RTC_GEOMETRY_TYPE_TRIANGLE));
    d.check("creating a triangle geometry");
    rtcSetGeometryBuildQuality(g.get(), build);
    // Shared buffers: Embree reads the mesh's arrays in place (positions carry the
    // 4 readable bytes after the last one that Embree's 16-byte loads need, mesh.h).
    rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, m.positions.data(), 0,
                               sizeof(Vec3), m.positions.size());
    rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, m.triangles.data(), 0,
                               sizeof(Triangle), m.triangles.size());
    rtcCommitGeometry(g.get());
    rtcAttachGeometryByID(d.scene.get(), g.get(), id++);
    d.check(fmt::format("adding {}", m.source).c_str());
  }
  sphere_geom_ = id;
  if (!scene.spheres.empty()) {
    for (const Sphere& s : scene.spheres)
      d.spheres.insert(d.spheres.end(), {s.center.x, s.center.y, s.center.z, s.radius});
    d.spheres.push_back(0);  // keeps 16-byte reads in bounds, as for triangles
    const Geometry g(rtcNewGeometry(d.device.get(), RTC_GEOMETRY_TYPE_SPHERE_POINT));
    rtcSetSharedGeometryBuffer(g.get(), RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, d.spheres.data(), 0,
                               4 * sizeof(float), scene.spheres.size());
    rtcCommitGeometry(g.get());
    rtcAttachGeometryByID(d.scene.get(), g.get(), id);
    d.check("adding the exact spheres");
  }
  rtcCommitScene(d.scene.get());
  d.check("building the scene");
}

std::string Accel::isa() const {
  RTCDevice d = impl_->device.get();
  if (rtcGetDeviceProperty(d, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED)) return "AVX-512 (native 16-wide)";
  if (rtcGetDeviceProperty(d, RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED)) return "AVX/AVX2 (native 8-wide)";
  return "SSE (4-wide)";
}

Accel::~Accel() = default;

void Accel::corners(const Hit& h, Vec3* p) const {
  const Mesh& m = scene_.meshes[h.geom];
  const Triangle& tri = m.triangles[h.prim];
  for (int k = 0; k < 3; ++k) p[k] = m.positions[tri.v[k]];
}

void Accel::settle_edge_tie(Vec3 origin, Vec3 dir, double t, Hit& h) const {
  // Every triangle whose bounds reach the hit point is a candidate: those that hold it
  // (within rounding) always are, whatever Embree's BVH, so the winner is the same on
  // every ISA. The radius only has to cover the point's float rounding. Each candidate,
  // the reported one too, is met by the same scalar code (ray_plane_point).
  const Vec3 p = origin + float(t) * dir;
  const float scale = std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z), float(t)});
  RTCPointQuery query{p.x, p.y, p.z, 0.0f, 1e-6f * scale + 1e-30f};
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  EdgeTie tie{scene_, sphere_geom_, origin, dir, t, -std::numeric_limits<double>::infinity(), h.geom, h.prim};
  rtcPointQuery(impl_->scene.get(), &query, &context, consider_candidate, &tie);
  h.geom = tie.geom, h.prim = tie.prim;
}

void Accel::recompute(Vec3 origin, const Vec3* dirs, int count, Hit* hits) const {
  // The triangles' hits, all lanes at once (a lane that met no triangle repeats the
  // first that did); the triangles' corners first, then their positions, so that the
  // loads of the 16 lanes overlap.
  alignas(64) RayPlaneBatch batch;
  const Triangle* tri[RayPlaneBatch::width];
  const Mesh* mesh[RayPlaneBatch::width];
  auto on_triangle = [&](int i) { return i < count && hits[i].geom != no_index && hits[i].geom != sphere_geom_; };
  int first = 0;
  while (first < count && !on_triangle(first)) ++first;
  if (first < count) {
    for (int i = 0; i < RayPlaneBatch::width; ++i) {
      const int k = on_triangle(i) ? i : first;
      mesh[i] = &scene_.meshes[hits[k].geom];
      tri[i] = &mesh[i]->triangles[hits[k].prim];
      batch.dx[i] = dirs[k].x, batch.dy[i] = dirs[k].y, batch.dz[i] = dirs[k].z;
    }
    for (int i = 0; i < RayPlaneBatch::width; ++i) {
      const Vec3 *a = &mesh[i]->positions[tri[i]->v[0]], *b = &mesh[i]->positions[tri[i]->v[1]],
                 *c = &mesh[i]->positions[tri[i]->v[2]];
      batch.ax[i] = a->x, batch.ay[i] = a->y, batch.az[i] = a->z;
      batch.bx[i] = b->x, batch.by[i] = b->y, batch.bz[i] = b->z;
      batch.cx[i] = c->x, batch.cy[i] = c->y, batch.cz[i] = c->z;
    }
    ray_plane_(origin, batch);
  }
  for (int i = 0; i < count; ++i) {
    Hit& h = hits[i];
    if (h.geom == no_index) continue;
    if (h.geom == sphere_geom_) {
      place_on_sphere(origin, dirs[i], h);
    } else if (batch.ready[i]) {
      h.t = batch.hit_t[i], h.u = batch.hit_u[i], h.v = batch.hit_v[i];
    } else {
      finish_near_edge(origin, dirs[i], batch.lane(i), h);
    }
  }
}

void Accel::place_on_sphere(Vec3 origin, Vec3 dir, Hit& h) const {
  const Sphere& s = scene_.spheres[h.prim];
  const ExactHit e = exact_sphere_hit(origin, dir, s.center, s.radius);
  h.t = e.t, h.u = e.u, h.v = e.v;
}

void Accel::settle_choices(Vec3 origin, const Vec3* dirs, int count, Hit* hits) const {
  // Embree's barycentrics are within about 1e-6 of the exact ones on every ISA, so a ray
  // that they put farther than edge_band + that from every edge meets that triangle on
  // every ISA; the rest are settled as recompute() settles them (which keeps a triangle
  // that holds the point best).
  constexpr float embree_error = 1e-5f;
  for (int i = 0; i < count; ++i) {
    Hit& h = hits[i];
    if (h.geom == no_index) continue;
    if (h.geom == sphere_geom_) {
      place_on_sphere(origin, dirs[i], h);
      continue;
    }
    if (std::min({h.u, h.v, 1 - h.u - h.v}) < float(edge_band) + embree_error) {
      Vec3 p[3];
      corners(h, p);
      const RayPlanePoint r = ray_plane_point(origin, dirs[i], p[0], p[1], p[2]);
      if (r.valid) settle_edge_tie(origin, dirs[i], r.t, h);
    }
    h.t = h.u = h.v = 0;
  }
}

void Accel::finish_near_edge(Vec3 origin, Vec3 dir, RayPlanePoint r, Hit& h) const {
  Vec3 p[3];
  corners(h, p);
  // Near an edge Embree's ISAs may disagree on the triangle: the one holding the point in double.
  if (r.valid && r.inside() < edge_band) {
    const Hit reported = h;
    settle_edge_tie(origin, dir, r.t, h);
    if (h.geom != reported.geom || h.prim != reported.prim) {
      corners(h, p);
      r = ray_plane_point(origin, dir, p[0], p[1], p[2]);
    }
  }
  const ExactHit e = exact_triangle_hit(r, origin, dir, p[0], p[1], p[2]);
  h.t = e.t, h.u = e.u, h.v = e.v;
}

void Accel::finish_hits(Vec3 origin, const Vec3* dirs, int count, Hit* hits, HitValues values) const {
  switch (values) {
    case HitValues::exact: recompute(origin, dirs, count, hits); break;
    case HitValues::choice: settle_choices(origin, dirs, count, hits); break;
    case HitValues::embree: break;
  }
}

void Accel::trace_packet(Vec3 origin, const Vec3* dirs, int count, Hit* hits, RayMode mode,
                         HitValues values) const {
  if (mode == RayMode::single) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (int i = 0; i < count; ++i) {
      RTCRayHit rh;
      rh.ray.org_x = origin.x, rh.ray.org_y = origin.y, rh.ray.org_z = origin.z;
      rh.ray.dir_x = dirs[i].x, rh.ray.dir_y = dirs[i].y, rh.ray.dir_z = dirs[i].z;
      rh.ray.tnear = 0.0f;
      rh.ray.tfar = std::numeric_limits<float>::infinity();
      rh.ray.time = 0.0f;
      rh.ray.mask = 0xFFFFFFFFu;
      rh.ray.id = unsigned(i);
      rh.ray.flags = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(impl_->scene.get(), &context, &rh);
      hits[i] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID
                    ? Hit{}
                    : Hit{rh.hit.geomID, rh.hit.primID, rh.hit.u, rh.hit.v, rh.ray.tfar};
    }
    finish_hits(origin, dirs, count, hits, values);
    return;
  }
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[packet_size];
  for (int i = 0; i < packet_size; ++i) {
    const bool on = i < count;
    valid[i] = on ? -1 : 0;
    const Vec3 dir = on ? dirs[i] : Vec3{0, 0, 1};
    rh.ray.org_x[i] = origin.x;
    rh.ray.org_y[i] = origin.y;
    rh.ray.org_z[i] = origin.z;
    rh.ray.dir_x[i] = dir.x;
    rh.ray.dir_y[i] = dir.y;
    rh.ray.dir_z[i] = dir.z;
    rh.ray.tnear[i] = 0.0f;
    rh.ray.tfar[i] = std::numeric_limits<float>::infinity();
    rh.ray.time[i] = 0.0f;
    rh.ray.mask[i] = 0xFFFFFFFFu;
    rh.ray.id[i] = unsigned(i);
    rh.ray.flags[i] = 0;
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  if (mode == RayMode::packet16_coherent) context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect16(valid, impl_->scene.get(), &context, &rh);
  for (int i = 0; i < count; ++i) {
    Hit& h = hits[i];
    if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
      h = Hit{};
      continue;
    }
    h.geom = rh.hit.geomID[i];
    h.prim = rh.hit.primID[i];
    h.u = rh.hit.u[i];
    h.v = rh.hit.v[i];
    h.t = rh.ray.tfar[i];
  }
  finish_hits(origin, dirs, count, hits, values);
}

}  // namespace shadecast
