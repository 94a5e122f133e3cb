// Renders a prepared scene into a Framebuffer, as the settings say: the pre-pass, then
// image tiles over tbb::parallel_for, each tile traced in 4x4-pixel packets and shaded
// per sample. Every pixel is computed from its own samples in a fixed order, so the
// image is the same bit for bit for any thread count.
#pragma once

#include <functional>
#include <vector>

#include "shadecast/scene/render_settings.h"
#include "scene/scene.h"
#include "shade/features.h"
#include "trace/accel.h"
#include "shadecast/trace/framebuffer.h"

namespace shadecast {

// What a render did: the feature set it derived, the kernel that shaded the frame (what
// `--stats` prints), its times, and the pixels the last guard had to zero.
struct RenderReport {
  FeatureSet features;
  KernelChoice kernel;
  CpuTarget target;          // the ISA Embree ran and the kernels' clone (accel.target())
  double prepass_s = 0;      // flat face pass / Gouraud vertex pass
  double trace_shade_s = 0;  // primary rays and shading
  // Pixels (of RGBA or a layer) whose value was NaN or infinite and was stored as 0
  // (numerics.h, stored_value): 0 unless an input overflowed float or there is a bug.
  size_t nonfinite_pixels = 0;
};

// Called from worker threads after each finished tile (must be thread-safe).
using TileProgress = std::function<void(size_t done, size_t total)>;

// Throws std::invalid_argument for a crop outside the image, std::logic_error for a
// Gouraud or Phong frame of a scene prepared without vertex normals.
Framebuffer render(const Scene& scene, const Accel& accel, const RenderSettings& settings,
                   RenderReport* report = nullptr, const TileProgress& on_tile = {});

// The floor a frame cannot beat: the same primary rays (the same tile loop, packets,
// samples and threads) cast with Embree alone (its own hit values, HitValues::embree),
// no recomputed hit, surface, shading or storing. Returns
// seconds. The benchmarks print every result as a ratio to it.
double trace_only(const Scene& scene, const Accel& accel, const RenderSettings& settings,
                  RayMode mode = RayMode::packet16_coherent);

// The `id` AOV numbers primitives globally: the triangles of the meshes in scene order,
// then the spheres. Entry g is the first id of geometry g (mesh g; the spheres at
// meshes.size()), so a hit's id is first[geom] + prim.
std::vector<uint32_t> first_primitive_ids(const Scene& scene);
// The same for the face AOV: where each mesh's OBJ faces start, scene-wide (polygons.h,
// obj_face), then the spheres, one face each.
std::vector<uint32_t> first_face_ids(const Scene& scene);

}  // namespace shadecast
