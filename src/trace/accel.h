// The ray-intersection seam: the only unit that includes Embree. One device, one scene,
// one triangle geometry per mesh over the mesh's own buffers (shared, not copied) and
// one sphere geometry for all exact spheres, committed once, with Embree's robust
// (watertight) triangle test. Callers trace packets of
// up to 16 primary rays from a common origin and get plain Hit records back.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "shadecast/base/index.h"
#include "scene/scene.h"

namespace shadecast {

struct Hit {
  uint32_t geom = no_index;  // mesh index; meshes.size() means the spheres; no_index: a miss
  uint32_t prim = 0;     // triangle (or sphere) index within it
  float u = 0, v = 0;    // Embree's barycentrics: P = (1-u-v) p0 + u p1 + v p2
  float t = 0;           // hit distance along the unit ray direction
};

// How the BVH is built: Embree's default SAH build (`quality`, the best traversal) or
// its Morton build (`fast`: RTC_BUILD_QUALITY_LOW, about 2.5x quicker to build, slower to
// trace). `shadecast render` picks fast when it renders one frame, quality for more
// (bench/RESULTS.md measures both).
enum class BuildQuality { quality, fast };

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
  explicit Accel(const Scene& scene, BuildQuality quality = BuildQuality::quality);
  ~Accel();
  Accel(const Accel&) = delete;
  Accel& operator=(const Accel&) = delete;

  // Traces `count` (<= 16) coherent primary rays from `origin` along unit `dirs`
  // (rtcIntersect16 with the coherent flag; lanes past `count` are inactive).
  void trace_packet(Vec3 origin, const Vec3* dirs, int count, Hit* hits,
                    RayMode mode = RayMode::packet16_coherent) const;

  uint32_t sphere_geometry() const { return sphere_geom_; }

  // The ISA class Embree chose on this machine, from the packet widths it supports
  // natively: "AVX-512 (native 16-wide)", "AVX/AVX2 (native 8-wide)" or "SSE (4-wide)".
  std::string isa() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  uint32_t sphere_geom_;
};

}  // namespace shadecast
