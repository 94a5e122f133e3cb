// SPDX-License-Identifier: Apache-2.0
#include "trace/render.h"

#include <atomic>
#include <cfloat>
#include <chrono>
#include <stdexcept>
#include <type_traits>

#if defined(__x86_64__)
#include <emmintrin.h>
#endif

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "base/arena_threads.h"
#include "shade/point_lighting.h"
#include "shade/prepass.h"
#include "trace/frame_plan.h"
#include "trace/surface.h"

namespace shadecast {
namespace {

// pixel -> block (a packet of 4 x 4 rays) -> tile (4 x 4 blocks, one task) -> frame, as
// Embree's tutorials layer renderPixel, renderTile and renderFrame.
constexpr int tile_size = 16;
constexpr int block = 4;
constexpr int packet = Accel::packet_size;
// A block is one packet of rays and one batch of points to light (shading_kernel.h).
static_assert(block * block == packet && packet == batch_width, "a 4x4 block is one Embree packet and one batch");
static_assert(tile_size % block == 0, "a tile is whole blocks");

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The trace-only floor's "lighting": nothing is reconstructed, lit or stored.
struct NoLighting {
  static constexpr bool shades = false;
  explicit NoLighting(const LightingSetup&) {}
};

// The pixels of the block at (bx, by), clipped to (x1, y1), in packet order.
int block_pixels(int bx, int by, int x1, int y1, int* px, int* py) {
  int count = 0;
  for (int y = by; y < std::min(by + block, y1); ++y)
    for (int x = bx; x < std::min(bx + block, x1); ++x) {
      px[count] = x;
      py[count] = y;
      ++count;
    }
  return count;
}

// Stratified sample i of n along one axis: offset (i + 0.5) / n in the pixel, as the
// spec says, plus the settings' sample offset (0 unless validation asks for another
// position; + 0 leaves the offset's bits as they are).
float sample_offset(int i, int n, float shift) { return (float(i) + 0.5f) / float(n) + shift; }

// The primary rays of those pixels for stratified sample (i, j) of n x n. Out of line on
// purpose: on its own GCC vectorises the 16 directions' normalisation; inlined into the
// tile loop it did not (measured: the tile loop 4% of the frame slower).
[[gnu::noinline]] void sample_rays(const Camera& cam, const int* px, const int* py, int count, int i, int j, int n,
                                   float shift_x, float shift_y, Vec3* dirs) {
  const float ox = sample_offset(i, n, shift_x), oy = sample_offset(j, n, shift_y);
  for (int k = 0; k < count; ++k) dirs[k] = cam.ray_direction(float(px[k]), float(py[k]), ox, oy);
}

// The per-sample AOVs of one pixel, from its centre sample (`tex`: a textured hit's
// coordinate, or null).
void write_aovs(Framebuffer& fb, size_t pixel, const Hit& h, const Surface& s, const FramePlan& f,
                const TexturedHit* tex = nullptr) {
  if (fb.aovs.uv && tex && tex->maps) {
    fb.uv[2 * pixel] = tex->uv.u;
    fb.uv[2 * pixel + 1] = tex->uv.v;
  }
  if (fb.aovs.z) fb.z[pixel] = h.t;
  if (fb.aovs.n) fb.normal[pixel] = s.normal;
  if (fb.aovs.p) fb.position[pixel] = to_float(f.surfaces.scene.origin + to_double(s.position));
  if (fb.aovs.id) fb.id[pixel] = f.first_id[h.geom] + h.prim;
  if (fb.aovs.face) {
    const std::vector<Mesh>& meshes = f.surfaces.scene.meshes;
    fb.face[pixel] = f.first_face[h.geom] + (h.geom < meshes.size() ? obj_face(meshes[h.geom], h.prim) : h.prim);
  }
}

// A pixel's RGBA: inv x (sum, covered), the colour through the last guard (numerics.h,
// stored_value: finite and > 0, else +0). On x86-64 in four SSE lanes (its baseline:
// every x86-64 CPU runs these instructions), the same products and choices as
// stored_value per channel, so the same bits, in a third of the instructions:
// frame/floor 0.01-0.02 lower on none and Phong (bench/RESULTS.md, issue 34 item 4).
SHADECAST_INLINE void store_rgba(float* out, Rgb sum, int covered, float inv, bool& nonfinite) {
#if defined(__x86_64__)
  const __m128 v = _mm_mul_ps(_mm_set1_ps(inv), _mm_setr_ps(sum.r, sum.g, sum.b, float(covered)));
  const __m128 finite = _mm_cmple_ps(_mm_andnot_ps(_mm_set1_ps(-0.0f), v), _mm_set1_ps(FLT_MAX));
  const __m128 alpha = _mm_castsi128_ps(_mm_setr_epi32(0, 0, 0, -1));
  const __m128 keep = _mm_or_ps(_mm_and_ps(finite, _mm_cmpgt_ps(v, _mm_setzero_ps())), alpha);
  _mm_storeu_ps(out, _mm_and_ps(keep, v));
  nonfinite = nonfinite | ((_mm_movemask_ps(finite) & 7) != 7);
#else
  const Rgb mean = stored_value(inv * sum, nonfinite);
  out[0] = mean.r;
  out[1] = mean.g;
  out[2] = mean.b;
  out[3] = float(covered) * inv;
#endif
}

// The box filter: a pixel's value is the mean of its n x n samples, through the last
// guard (numerics.h). Returns whether some value was not finite.
SHADECAST_INLINE bool resolve(Framebuffer& fb, size_t pixel, Rgb sum, int covered, const Rgb* layer_sum, size_t nl,
                              float inv) {
  bool nonfinite = false;
  store_rgba(&fb.rgba[4 * pixel], sum, covered, inv, nonfinite);
  Rgb* layers = fb.layers.data() + pixel * nl;
  for (size_t l = 0; l < nl; ++l) layers[l] = stored_value(inv * layer_sum[l], nonfinite);
  return nonfinite;
}

// A textured hit's sample (the equation with textures, lighting.h): its coefficients
// with the maps applied; Phong lights the point with them (`material` keeps them until
// the flush), the others compose the pre-pass's term sums (flat, Gouraud) or show kd
// (none) into `out`. Returns whether the value is in `out` (not handed to `lighting`).
template <ShadingMode M, class Lighting>
bool textured_sample(const FramePlan& f, const Surface& s, const TexturedHit& tex, Lighting& lighting, uint32_t k,
                     Material& material, Rgb* out) {
  const TextureSampler& sampler = *f.surfaces.scene.texture_sampler;
  const TextureFilter filter = f.sampling.texture_filter;
  const MaterialMaps& maps = *tex.maps;
  material = textured_material(*tex.material, map_value(sampler, maps.ka, tex.uv, tex.footprint, filter),
                               map_value(sampler, maps.kd, tex.uv, tex.footprint, filter),
                               map_value(sampler, maps.ks, tex.uv, tex.footprint, filter));
  // Only the generic kernel carries layers (the specialised ones: the colour alone).
  const LayerSet layers = std::is_same_v<Lighting, LayeredLighting> ? f.lighting.layers : LayerSet{};
  if (s.material) {
    lighting.add({s.position, s.normal, s.to_eye}, material, k);
    return false;
  }
  if constexpr (M == ShadingMode::none) {
    out[0] = material.kd;
    if constexpr (std::is_same_v<Lighting, LayeredLighting>) unlit_layers(material.kd, layers, out + 1);
  } else {
    compose_textured(material, s.values, layers, out);
  }
  return true;
}

// The one tile loop: every kernel (Lighting = BatchLighting or LayeredLighting) and the
// trace-only floor (NoLighting) run it; the shading mode is a template parameter, and
// so is `Textured` (a scene with maps: textured hits take textured_sample; a scene
// without runs the loop as it always was).
// Per block and sample: trace the packet, reconstruct each hit's surface, add known
// values at once and hand points to light to `lighting`, which lights them together
// at the end of the sample. Each pixel gets one value per sample, so deferring the
// lighting does not change the order of any sum. Returns the pixels with a non-finite
// value.
template <ShadingMode M, class Lighting, bool Textured>
size_t render_tile(const FramePlan& f, const Prepass<M>& pre, const Accel& accel, Crop tile, Framebuffer& fb) {
  const int n = f.sampling.n;
  const int aov_sample = n / 2;  // the sample nearest the pixel centre feeds the AOVs
  const Camera& cam = f.surfaces.camera;
  // Only the generic kernel carries layers: for the others nl is a compile-time 0 and
  // every layer loop below folds away.
  constexpr bool layered = std::is_same_v<Lighting, LayeredLighting>;
  const size_t nl = layered ? f.stride - 1 : 0, stride = layered ? f.stride : 1;
  Vec3 dirs[packet];
  Hit hits[packet];
  int px[packet], py[packet];
  Rgb sum[packet];
  int covered[packet];
  // Per-sample layer sums and the Gouraud interpolation's values: on the stack when no
  // layers are carried (the specialised kernels), so a tile allocates nothing then.
  Rgb small[1];
  // A textured frame's Gouraud interpolates term sums (3 + 2 per light layer).
  const size_t scratch_size = Textured ? std::max(stride, 3 + 2 * f.lighting.layers.lights) : stride;
  std::vector<Rgb> layer_sum(packet * nl), big(nl > 0 || Textured ? scratch_size : 0), composed(Textured ? stride : 0);
  Rgb* scratch = nl > 0 || Textured ? big.data() : small;
  Material textured_materials[Textured ? packet : 1];
  TexturedHit tex;
  Lighting lighting(f.lighting);
  size_t nonfinite = 0;

  for (int by = tile.y0; by < tile.y1; by += block) {
    for (int bx = tile.x0; bx < tile.x1; bx += block) {
      const int count = block_pixels(bx, by, tile.x1, tile.y1, px, py);
      std::fill(sum, sum + count, Rgb{});
      std::fill(covered, covered + count, 0);
      std::fill(layer_sum.begin(), layer_sum.begin() + std::ptrdiff_t(count * nl), Rgb{});
      auto add = [&](uint32_t k, const Rgb* values) {
        sum[k] += values[0];
        for (size_t l = 0; l < nl; ++l) layer_sum[k * nl + l] += values[1 + l];
      };
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          sample_rays(cam, px, py, count, i, j, n, f.sampling.shift_x, f.sampling.shift_y, dirs);
          accel.trace_packet(cam.eye, dirs, count, hits, f.ray_mode, f.hit_values);
          if constexpr (Lighting::shades) {
            const bool aov = fb.aovs.any_sampled() && i == aov_sample && j == aov_sample;
            for (int k = 0; k < count; ++k) {
              const Hit& h = hits[k];
              if (h.geom == no_index) {
                sum[k] += f.surfaces.scene.background;
                continue;
              }
              ++covered[k];
              if constexpr (Textured) {
                tex.sample_x = px[k] + double(sample_offset(i, n, f.sampling.shift_x));
                tex.sample_y = py[k] + double(sample_offset(j, n, f.sampling.shift_y));
              }
              const Surface s = surface_at<M, Textured>(f.surfaces, pre, h, dirs[k], aov && fb.aovs.n,
                                                        aov && fb.aovs.p, stride, scratch, &tex);
              if (Textured && tex.maps) {
                if (textured_sample<M>(f, s, tex, lighting, uint32_t(k), textured_materials[Textured ? k : 0],
                                       composed.data()))
                  add(uint32_t(k), composed.data());
              } else if (s.material) {
                lighting.add({s.position, s.normal, s.to_eye}, *s.material, uint32_t(k));
              } else {
                add(uint32_t(k), s.values);
              }
              if (aov) write_aovs(fb, fb.index(px[k], py[k]), h, s, f, Textured ? &tex : nullptr);
            }
            lighting.flush(add);
          }
        }
      }
      if constexpr (Lighting::shades) {
        const float inv = 1.0f / float(n * n);
        for (int k = 0; k < count; ++k)
          nonfinite += resolve(fb, fb.index(px[k], py[k]), sum[k], covered[k], layer_sum.data() + k * nl, nl, inv);
      }
    }
  }
  return nonfinite;
}

// Runs render_tile<M, Lighting, Textured> over the window's tiles in parallel; `on_tile` after each.
template <ShadingMode M, class Lighting, bool Textured = false>
size_t render_tiles(const FramePlan& f, const Prepass<M>& pre, const Accel& accel, Framebuffer& fb,
                    const TileProgress& on_tile) {
  const Crop window = f.window;
  const int tiles_x = (window.x1 - window.x0 + tile_size - 1) / tile_size;
  const int tiles_y = (window.y1 - window.y0 + tile_size - 1) / tile_size;
  const size_t total = size_t(tiles_x) * size_t(tiles_y);
  std::atomic<size_t> done{0}, nonfinite{0};
  tbb::parallel_for(tbb::blocked_range2d<int>(0, tiles_y, 1, 0, tiles_x, 1), [&](const tbb::blocked_range2d<int>& r) {
    for (int ty = r.rows().begin(); ty < r.rows().end(); ++ty)
      for (int tx = r.cols().begin(); tx < r.cols().end(); ++tx) {
        const Crop tile{window.x0 + tx * tile_size, window.y0 + ty * tile_size,
                        std::min(window.x0 + (tx + 1) * tile_size, window.x1),
                        std::min(window.y0 + (ty + 1) * tile_size, window.y1)};
        nonfinite += render_tile<M, Lighting, Textured>(f, pre, accel, tile, fb);
        if (on_tile) on_tile(++done, total);
      }
  });
  return nonfinite;
}

// The threads of a frame's arena: its settings' (0: all; clamped to TBB's limit,
// base/arena_threads.h), or the calling thread alone for a frame of at most
// `serial_samples` samples, where waking the pool costs more than it saves (a 64 x 36
// frame is 12 tiles; issue 34 item 5, bench/RESULTS.md). The bits are the same on any
// number of threads.
constexpr size_t serial_samples = 64 * 64;
int frame_threads(const FramePlan& f) {
  const size_t samples = size_t(f.window.x1 - f.window.x0) * size_t(f.window.y1 - f.window.y0) *
                         size_t(f.sampling.n) * size_t(f.sampling.n);
  if (samples <= serial_samples) return 1;
  return arena_threads(f.threads);
}

// A frame in shading mode M: its pre-pass (the mode's own values), then the tile loop
// of its kernel, textured where the scene has maps (features.h).
template <ShadingMode M>
void render_frame(const FramePlan& f, const Accel& accel, Framebuffer& fb, const TileProgress& on_tile,
                  RenderReport& r) {
  auto t0 = std::chrono::steady_clock::now();
  const Prepass<M> pre = run_prepass<M>(f.surfaces.scene, {f.surfaces.camera.eye, f.surfaces.faces, f.flat_point},
                                        f.lighting);
  r.prepass_s = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  const bool generic = f.kernel.generic;
  r.nonfinite_pixels = f.features.textured
                           ? (generic ? render_tiles<M, LayeredLighting, true>(f, pre, accel, fb, on_tile)
                                      : render_tiles<M, BatchLighting, true>(f, pre, accel, fb, on_tile))
                       : generic ? render_tiles<M, LayeredLighting>(f, pre, accel, fb, on_tile)
                                 : render_tiles<M, BatchLighting>(f, pre, accel, fb, on_tile);
  r.trace_shade_s = seconds_since(t0);
}

}  // namespace

Framebuffer render(const Scene& scene, const Accel& accel, const RenderSettings& settings, RenderReport* report,
                   const TileProgress& on_tile) {
  const FramePlan f = plan_frame(scene, accel, settings);
  const Crop window = f.window;
  tbb::task_arena arena(frame_threads(f));
  // Made on the frame's threads: its arrays are faulted in by them (framebuffer.cpp).
  Framebuffer fb = arena.execute(
      [&] { return Framebuffer(window.x1 - window.x0, window.y1 - window.y0, f.aovs, scene.light_names()); });
  fb.x0 = window.x0;
  fb.y0 = window.y0;
  fb.full_width = f.full_width;
  fb.full_height = f.full_height;
  fb.camera = settings.camera;  // its EXR header's worldToCamera and worldToNDC

  RenderReport r;
  r.features = f.features;
  r.kernel = f.kernel;
  r.target = accel.target();
  arena.execute([&] {
    // The one switch on the shading mode.
    switch (settings.shading) {
      case ShadingMode::none: return render_frame<ShadingMode::none>(f, accel, fb, on_tile, r);
      case ShadingMode::flat: return render_frame<ShadingMode::flat>(f, accel, fb, on_tile, r);
      case ShadingMode::gouraud: return render_frame<ShadingMode::gouraud>(f, accel, fb, on_tile, r);
      case ShadingMode::phong: break;
    }
    render_frame<ShadingMode::phong>(f, accel, fb, on_tile, r);
  });
  if (report) *report = r;
  return fb;
}

double trace_only(const Scene& scene, const Accel& accel, const RenderSettings& settings, RayMode mode) {
  FramePlan f = plan_frame(scene, accel, settings);
  // Embree alone: its own hit values, not the recomputation (which the frame pays).
  f.ray_mode = mode;
  f.hit_values = HitValues::embree;
  Framebuffer unused(0, 0, AovSet{});
  const Prepass<ShadingMode::phong> none;
  tbb::task_arena arena(frame_threads(f));
  const auto t0 = std::chrono::steady_clock::now();
  arena.execute([&] { render_tiles<ShadingMode::phong, NoLighting>(f, none, accel, unused, {}); });
  return seconds_since(t0);
}

}  // namespace shadecast
