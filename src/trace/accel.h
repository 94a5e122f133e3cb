// SPDX-License-Identifier: Apache-2.0
// The ray-intersection seam: the only unit that includes Embree. One device, one scene,
// one triangle geometry per mesh over the mesh's own buffers (shared, not copied) and
// one sphere geometry for all exact spheres, committed once, with Embree's robust
// (watertight) triangle test. Callers trace packets of
// up to 16 primary rays from a common origin and get plain Hit records back: Embree's
// choice of primitive, with the distance and barycentrics recomputed from it
// (exact_hit.h), so that a hit is the same on every instruction set.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "base/cpu_target.h"
#include "shadecast/base/index.h"
#include "scene/scene.h"

namespace shadecast {

struct RayPlaneBatch;  // trace/exact_hit.h
struct RayPlanePoint;

struct Hit {
  uint32_t geom = no_index;  // mesh index; meshes.size() means the spheres; no_index: a miss
  uint32_t prim = 0;     // triangle (or sphere) index within it
  float u = 0, v = 0;    // barycentrics in Embree's convention: P = (1-u-v) p0 + u p1 + v p2
  float t = 0;           // hit distance along the unit ray direction
};

// Where a hit's t, u and v come from. `exact` (the renderer's): recomputed from the
// primitive Embree chose, in double (exact_hit.h), the same bits on every ISA.
// `choice`: only the choice made the same on every ISA (the triangle settled where the
// ray is near an edge: settle_edge_tie), t, u, v of triangles left 0, for a frame that
// reads none of them (flat and none shading without the Z, P AOVs or maps: render.cpp's
// reads_hit_point); spheres still get their exact t. `embree`: Embree's own, which its
// AVX-512, AVX2 and SSE kernels round differently; only the trace-only floor
// (render.h) and the benchmark that prices the recomputation use it.
enum class HitValues { exact, choice, embree };

// How the BVH is built: Embree's default SAH build (`quality`, the best traversal) or
// its Morton build (`fast`: RTC_BUILD_QUALITY_LOW, about 3x quicker to build, slower to
// trace). Both give the same hits (exact_hit.h), so the choice moves time, never bits.
enum class BuildQuality { quality, fast };

// The build that costs least for a job of `primary_rays` over `primitives` triangles and
// spheres. The SAH build's extra time grows with the primitives and its saving with the
// rays: at 1M triangles it costs 183 ms more and saves 3.8 ms a 1080p frame of 2 M rays,
// so it pays back after about 100 primary rays a primitive (bench/RESULTS.md, issue 34
// item 3). `shadecast render --bvh auto` asks this over the frames it renders.
inline constexpr double quality_build_rays_per_primitive = 100;
constexpr BuildQuality cheapest_build(double primary_rays, double primitives) {
  return primary_rays >= quality_build_rays_per_primitive * primitives ? BuildQuality::quality : BuildQuality::fast;
}

// How trace_packet casts its rays. The renderer uses packet16_coherent, the fastest on
// the project's machine; the others are kept for the benchmark that shows why.
enum class RayMode {
  packet16_coherent,  // rtcIntersect16 with RTC_INTERSECT_CONTEXT_FLAG_COHERENT
  packet16,           // rtcIntersect16 without the flag
  single,             // rtcIntersect1 per ray
};

class Accel {
 public:
  static constexpr int packet_size = 16;  // rtcIntersect16: Embree's widest packet

  // Builds the BVH over the scene's meshes and spheres. The scene must outlive the
  // Accel: the triangle geometries read its buffers in place. Throws
  // std::invalid_argument for a triangle that indexes past its mesh's vertices (Embree
  // would read out of bounds), std::runtime_error with Embree's own message if Embree
  // fails; nothing is leaked either way (every Embree handle is owned).
  // `target.embree` is the ISA Embree runs (its `isa=` device config when pinned; the
  // default follows SHADECAST_ISA, base/cpu_target.h); the frame's kernel clone is read
  // from target() by render(). `values`: what render()'s hits carry (HitValues::embree
  // only for the benchmark that prices the recomputation, bench/targets).
  explicit Accel(const Scene& scene, BuildQuality quality = BuildQuality::quality,
                 CpuTarget target = CpuTarget::from_environment(), HitValues values = HitValues::exact);
  ~Accel();
  Accel(const Accel&) = delete;
  Accel& operator=(const Accel&) = delete;

  // Traces `count` (<= 16) coherent primary rays from `origin` along unit `dirs`
  // (rtcIntersect16 with the coherent flag; lanes past `count` are inactive).
  void trace_packet(Vec3 origin, const Vec3* dirs, int count, Hit* hits,
                    RayMode mode = RayMode::packet16_coherent, HitValues values = HitValues::exact) const;

  uint32_t sphere_geometry() const { return sphere_geom_; }

  const CpuTarget& target() const { return target_; }
  HitValues hit_values() const { return hit_values_; }
  // The ISA class Embree runs, from the packet widths it supports natively:
  // "AVX-512 (native 16-wide)", "AVX/AVX2 (native 8-wide)" or "SSE (4-wide)".
  std::string isa() const;

 private:
  // Replaces Embree's t, u, v of the hits [0, count) by exact_hit.h's; near an edge,
  // also Embree's choice of triangle by the one that holds the point (settle_edge_tie).
  void recompute(Vec3 origin, const Vec3* dirs, int count, Hit* hits) const;
  // HitValues::choice: the triangles settled where Embree's own barycentrics put the ray
  // near an edge (within edge_band and the float error of Embree's values), t, u, v 0.
  void settle_choices(Vec3 origin, const Vec3* dirs, int count, Hit* hits) const;
  // `h` becomes the triangle around the ray's point (at `t`) that holds it deepest in
  // double, the lowest (geom, prim) on a tie: Embree's point query finds the candidates.
  void settle_edge_tie(Vec3 origin, Vec3 dir, double t, Hit& h) const;
  void place_on_sphere(Vec3 origin, Vec3 dir, Hit& h) const;  // exact_sphere_hit's t
  // A triangle hit the batch left to finish (a ray near an edge, or in the plane).
  void finish_near_edge(Vec3 origin, Vec3 dir, RayPlanePoint r, Hit& h) const;
  void corners(const Hit& h, Vec3* p) const;  // the hit triangle's, into p[3]
  // Embree's hits [0, count) made as `values` asks (recompute, settle_choices or as they are).
  void finish_hits(Vec3 origin, const Vec3* dirs, int count, Hit* hits, HitValues values) const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
  const Scene& scene_;
  CpuTarget target_;
  HitValues hit_values_;
  void (*ray_plane_)(Vec3, RayPlaneBatch&);  // exact_hit.h's kernel, the clone of target_.kernels
  uint32_t sphere_geom_;
};

}  // namespace shadecast
