// Renders a prepared scene into a Framebuffer: the pre-pass, then image tiles over
// tbb::parallel_for, each tile traced in 4x4-pixel packets and shaded per sample.
// Every pixel is computed from its own samples in a fixed order, so the image is the
// same bit for bit for any thread count.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "shadecast/trace/accel.h"
#include "shadecast/shade/features.h"
#include "shadecast/trace/framebuffer.h"
#include "shadecast/scene/scene.h"

namespace shadecast {

// A crop window of the image, [x0, x1) x [y0, y1) in pixels (row 0 at the top).
struct Crop {
  int x0, y0, x1, y1;
};

// Crop i of n (0-based): the image cut into n bands of whole rows, as even as the
// height allows; the unit `render --tile i/n` hands to each machine.
Crop tile_of(int width, int height, int i, int n);

struct RenderOptions {
  int threads = 0;  // 0: all cores
  AovSet aovs;
  // automatic: the kernel specialised for the scene's feature set (features.h);
  // generic: the general kernel (--kernel generic), for comparison and as reference.
  KernelRequest kernel = KernelRequest::automatic;
  // Render only this window (the framebuffer holds just it: its data window). Every
  // pixel gets the bits it has in the whole frame.
  std::optional<Crop> crop;
  // Called from worker threads after each finished tile (must be thread-safe).
  std::function<void(size_t done, size_t total)> on_tile;
};

struct RenderTimes {
  double prepass_s = 0;      // flat face pass / Gouraud vertex pass
  double trace_shade_s = 0;  // primary rays and shading
  std::string kernel;        // KernelChoice::name() of the kernel that shaded
};

Framebuffer render(const Scene& scene, const Accel& accel, const RenderOptions& options,
                   RenderTimes* times = nullptr);

// The floor a frame cannot beat: the same primary rays (same tiles, packets, samples
// and threads) cast with Embree alone, no interpolation or shading. Returns seconds.
// The benchmarks print every result as a ratio to it.
double trace_only(const Scene& scene, const Accel& accel, int threads, RayMode mode = RayMode::packet16_coherent);

// The `id` AOV numbers primitives globally: the triangles of the meshes in scene order,
// then the spheres. Entry g is the first id of geometry g (mesh g; the spheres at
// meshes.size()), so a hit's id is first[geom] + prim.
std::vector<uint32_t> first_primitive_ids(const Scene& scene);

}  // namespace shadecast
