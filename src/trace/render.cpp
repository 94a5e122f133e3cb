#include "shadecast/trace/render.h"

#include <atomic>
#include <chrono>
#include <stdexcept>

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "shadecast/shade/features.h"
#include "shadecast/shade/interpolation.h"
#include "shadecast/shade/lighting.h"
#include "shadecast/shade/prepass.h"
#include "shadecast/shade/shading_kernel.h"

namespace shadecast {
namespace {

constexpr int tile_size = 16;  // pixels; a tile is 4 x 4 packets of 4 x 4 rays
constexpr int block = 4;       // a packet covers block x block pixels

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// One shaded sample: its colour and what the AOVs record.
struct Sample {
  Rgb rgb;
  Vec3 normal;
  Vec3 position;
};

class Shader {
 public:
  // `normal_aov`: the N AOV is wanted, so Gouraud computes the interpolated normal it
  // does not otherwise need.
  Shader(const Scene& scene, const Prepass& pre, const LayerSet& layers, uint32_t sphere_geom, bool normal_aov)
      : scene_(scene), pre_(pre), layers_(layers), sphere_geom_(sphere_geom), normal_aov_(normal_aov) {}

  // Shades one hit; writes its layers (layers.h) to layers_out[0, count()).
  Sample shade(const Hit& h, Vec3 dir, Rgb* layers_out) const {
    const Vec3 eye = scene_.camera.eye;
    const Vec3 p = eye + h.t * dir;  // the ray's true hit point (spec)
    const Vec3 v = -dir;
    const bool two_sided = scene_.desc.two_sided;
    if (h.geom == sphere_geom_) {
      // Exact spheres: always lit per pixel with their exact normal, (P - c) / r
      // renormalised (P carries the ray's rounding), whatever the shading mode.
      const Sphere& s = scene_.spheres[h.prim];
      Vec3 n = normalize_or(p - s.center, v);
      if (two_sided && dot(n, v) < 0) n = -n;  // seen from inside
      return {lit(p, n, v, s.material, layers_out), n, p};
    }

    const Mesh& mesh = scene_.meshes[h.geom];
    const Triangle& tri = mesh.triangles[h.prim];
    const Vec3 p0 = mesh.positions[tri.v[0]], p1 = mesh.positions[tri.v[1]],
               p2 = mesh.positions[tri.v[2]];
    const Vec3 ng = mesh.face_normals[h.prim];
    const bool flip = two_sided && faces_away(ng, p0, eye);
    const Vec3 ng_seen = flip ? -ng : ng;
    Barycentrics b = from_hit_uv(h.u, h.v);
    if (scene_.desc.interpolation == Interpolation::screen) {
      const Camera& c = scene_.camera;
      b = to_screen_space(b, c.view_depth(p0), c.view_depth(p1), c.view_depth(p2));
    }
    const Material& m = mesh.materials[mesh.material_ids[h.prim]];
    const size_t k = 1 + layers_.count();

    switch (scene_.desc.shading) {
      case ShadingMode::none:
        unlit_layers(m.kd, layers_, layers_out);
        return {m.kd, ng_seen, p};
      case ShadingMode::flat: {
        const Rgb* face = pre_.meshes[h.geom].face.data() + h.prim * k;
        for (size_t j = 1; j < k; ++j) layers_out[j - 1] = face[j];
        return {face[0], ng_seen, p};
      }
      case ShadingMode::gouraud: {
        const MeshPrepass& mp = pre_.meshes[h.geom];
        const Rgb* side = (flip ? mp.vertex_back : mp.vertex_front).data();
        const Rgb *c0 = side + tri.v[0] * k, *c1 = side + tri.v[1] * k, *c2 = side + tri.v[2] * k;
        for (size_t j = 1; j < k; ++j) layers_out[j - 1] = interpolate(c0[j], c1[j], c2[j], b);
        Vec3 n = ng_seen;
        if (normal_aov_) {
          n = phong_normal(mesh.normals[tri.v[0]], mesh.normals[tri.v[1]], mesh.normals[tri.v[2]], b, ng);
          if (flip) n = -n;
        }
        return {interpolate(c0[0], c1[0], c2[0], b), n, p};
      }
      case ShadingMode::phong: {
        Vec3 n = phong_normal(mesh.normals[tri.v[0]], mesh.normals[tri.v[1]],
                              mesh.normals[tri.v[2]], b, ng);
        if (flip) n = -n;
        return {lit(p, n, v, m, layers_out), n, p};
      }
    }
    return {};
  }

 private:
  Rgb lit(Vec3 p, Vec3 n, Vec3 v, const Material& m, Rgb* layers_out) const {
    return shade_with_layers({p, n, v}, m, scene_.lights, scene_.desc.ambient,
                             scene_.desc.specular_model, layers_, layers_out);
  }

  const Scene& scene_;
  const Prepass& pre_;
  LayerSet layers_;
  uint32_t sphere_geom_;
  bool normal_aov_;
};

// The pixels of the 4x4 block at (bx, by), clipped to (x1, y1), in packet order.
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

// The primary rays of those pixels for stratified sample (i, j) of n x n: offsets
// ((i + 0.5) / n, (j + 0.5) / n), as the spec says. The renderer and the trace-only
// floor both call this, so the floor casts exactly the renderer's rays.
void sample_rays(const Camera& cam, const int* px, const int* py, int count, int i, int j, int n, Vec3* dirs) {
  const float ox = (float(i) + 0.5f) / float(n), oy = (float(j) + 0.5f) / float(n);
  for (int k = 0; k < count; ++k) dirs[k] = cam.ray_direction(float(px[k]), float(py[k]), ox, oy);
}

void render_tile(const Scene& scene, const Accel& accel, const Shader& shader,
                 const std::vector<uint32_t>& first_id, int x0, int y0, int x1, int y1, Framebuffer& fb) {
  const int n = scene.desc.supersample;
  const int aov_sample = n / 2;  // the sample nearest the pixel centre feeds the AOVs
  const Camera& cam = scene.camera;
  const Rgb bg = scene.desc.background;
  Vec3 dirs[Accel::packet_size];
  Hit hits[Accel::packet_size];
  int px[Accel::packet_size], py[Accel::packet_size];
  Rgb sum[Accel::packet_size];
  int covered[Accel::packet_size];
  const size_t nl = fb.layer_set.count();
  std::vector<Rgb> layer_sum(Accel::packet_size * nl), layer_sample(nl);

  for (int by = y0; by < y1; by += block) {
    for (int bx = x0; bx < x1; bx += block) {
      const int count = block_pixels(bx, by, x1, y1, px, py);
      std::fill(sum, sum + count, Rgb{});
      std::fill(covered, covered + count, 0);
      std::fill(layer_sum.begin(), layer_sum.begin() + std::ptrdiff_t(count * nl), Rgb{});
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          sample_rays(cam, px, py, count, i, j, n, dirs);
          accel.trace_packet(cam.eye, dirs, count, hits);
          const bool aov = fb.aovs.any_sampled() && i == aov_sample && j == aov_sample;
          for (int k = 0; k < count; ++k) {
            const size_t pixel = fb.index(px[k], py[k]);
            if (hits[k].geom == Hit::miss) {
              sum[k] += bg;
              continue;
            }
            const Sample s = shader.shade(hits[k], dirs[k], layer_sample.data());
            sum[k] += s.rgb;
            for (size_t l = 0; l < nl; ++l) layer_sum[k * nl + l] += layer_sample[l];
            ++covered[k];
            if (aov) {
              if (fb.aovs.z) fb.z[pixel] = hits[k].t;
              if (fb.aovs.n) fb.normal[pixel] = s.normal;
              if (fb.aovs.p) fb.position[pixel] = to_float(scene.origin + to_double(s.position));
              if (fb.aovs.id) fb.id[pixel] = first_id[hits[k].geom] + hits[k].prim;
            }
          }
        }
      }
      // Box filter: the mean of the n x n samples.
      const float inv = 1.0f / float(n * n);
      for (int k = 0; k < count; ++k) {
        float* out = &fb.rgba[4 * fb.index(px[k], py[k])];
        const Rgb mean = finite_non_negative(inv * sum[k]);  // numerics.h: the last guard
        out[0] = mean.r;
        out[1] = mean.g;
        out[2] = mean.b;
        out[3] = float(covered[k]) * inv;
        Rgb* layers = fb.layers.data() + fb.index(px[k], py[k]) * nl;
        for (size_t l = 0; l < nl; ++l) layers[l] = finite_non_negative(inv * layer_sum[k * nl + l]);
      }
    }
  }
}

// The specialised tile loop (docs/kernels.md): the shading mode is a template
// parameter, there are no layers, and the samples that are lit per pixel (Phong
// triangles, exact spheres) are gathered into one PointBatch per packet and shaded 16
// at a time by the frame's batch kernel. Each value is computed as Shader::shade
// computes it, so a pixel gets the generic kernel's bits (tests/test_kernels.cpp).
template <ShadingMode M>
void render_tile_specialised(const Scene& scene, const Accel& accel, const Prepass& pre, BatchKernel kernel,
                             uint32_t sphere_geom, const std::vector<uint32_t>& first_id, int x0, int y0, int x1,
                             int y1, Framebuffer& fb) {
  const int n = scene.desc.supersample;
  const int aov_sample = n / 2;
  const Camera& cam = scene.camera;
  const Vec3 eye = cam.eye;
  const Rgb bg = scene.desc.background, ia = scene.desc.ambient;
  const bool two_sided = scene.desc.two_sided, screen = scene.desc.interpolation == Interpolation::screen;
  const AovSet& aovs = fb.aovs;
  Vec3 dirs[Accel::packet_size];
  Hit hits[Accel::packet_size];
  int px[Accel::packet_size], py[Accel::packet_size];
  Rgb sum[Accel::packet_size];
  int covered[Accel::packet_size];
  PointBatch batch;
  BatchSums sums;
  int lane_pixel[PointBatch::width];
  Rgb lane_ambient[PointBatch::width];

  for (int by = y0; by < y1; by += block) {
    for (int bx = x0; bx < x1; bx += block) {
      const int count = block_pixels(bx, by, x1, y1, px, py);
      std::fill(sum, sum + count, Rgb{});
      std::fill(covered, covered + count, 0);
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          sample_rays(cam, px, py, count, i, j, n, dirs);
          accel.trace_packet(eye, dirs, count, hits);
          const bool aov = aovs.any_sampled() && i == aov_sample && j == aov_sample;
          int lanes = 0;
          auto light_later = [&](int k, Vec3 p, Vec3 nrm, Vec3 v, const Material& m) {
            batch.set(lanes, {p, nrm, v}, m);
            lane_pixel[lanes] = k;
            lane_ambient[lanes] = ambient_term(m.ka, ia);
            ++lanes;
          };
          for (int k = 0; k < count; ++k) {
            const Hit& h = hits[k];
            if (h.geom == Hit::miss) {
              sum[k] += bg;
              continue;
            }
            ++covered[k];
            const Vec3 p = eye + h.t * dirs[k];
            const Vec3 v = -dirs[k];
            Vec3 normal;
            if (h.geom == sphere_geom) {
              const Sphere& sp = scene.spheres[h.prim];
              normal = normalize_or(p - sp.center, v);
              if (two_sided && dot(normal, v) < 0) normal = -normal;
              light_later(k, p, normal, v, sp.material);
            } else {
              const Mesh& mesh = scene.meshes[h.geom];
              const Triangle& tri = mesh.triangles[h.prim];
              const Vec3 ng = mesh.face_normals[h.prim];
              if constexpr (M == ShadingMode::none) {
                sum[k] += mesh.materials[mesh.material_ids[h.prim]].kd;
                if (aov && aovs.n) normal = two_sided && faces_away(ng, mesh.positions[tri.v[0]], eye) ? -ng : ng;
              } else if constexpr (M == ShadingMode::flat) {
                sum[k] += pre.meshes[h.geom].face[h.prim];
                if (aov && aovs.n) normal = two_sided && faces_away(ng, mesh.positions[tri.v[0]], eye) ? -ng : ng;
              } else {
                const Vec3 p0 = mesh.positions[tri.v[0]];
                const bool flip = two_sided && faces_away(ng, p0, eye);
                Barycentrics b = from_hit_uv(h.u, h.v);
                if (screen)
                  b = to_screen_space(b, cam.view_depth(p0), cam.view_depth(mesh.positions[tri.v[1]]),
                                      cam.view_depth(mesh.positions[tri.v[2]]));
                if constexpr (M == ShadingMode::gouraud) {
                  const MeshPrepass& mp = pre.meshes[h.geom];
                  const Rgb* side = (flip ? mp.vertex_back : mp.vertex_front).data();
                  sum[k] += interpolate(side[tri.v[0]], side[tri.v[1]], side[tri.v[2]], b);
                  if (aov && aovs.n) {
                    normal = phong_normal(mesh.normals[tri.v[0]], mesh.normals[tri.v[1]], mesh.normals[tri.v[2]], b, ng);
                    if (flip) normal = -normal;
                  }
                } else {
                  normal = phong_normal(mesh.normals[tri.v[0]], mesh.normals[tri.v[1]], mesh.normals[tri.v[2]], b, ng);
                  if (flip) normal = -normal;
                  light_later(k, p, normal, v, mesh.materials[mesh.material_ids[h.prim]]);
                }
              }
            }
            if (aov) {
              const size_t pixel = fb.index(px[k], py[k]);
              if (aovs.z) fb.z[pixel] = h.t;
              if (aovs.n) fb.normal[pixel] = normal;
              if (aovs.p) fb.position[pixel] = to_float(scene.origin + to_double(p));
              if (aovs.id) fb.id[pixel] = first_id[h.geom] + h.prim;
            }
          }
          if (lanes > 0) {
            batch.pad(lanes);
            kernel(batch, scene.lights, sums);
            for (int l = 0; l < lanes; ++l) sum[lane_pixel[l]] += sums.total(l, lane_ambient[l]);
          }
        }
      }
      const float inv = 1.0f / float(n * n);
      for (int k = 0; k < count; ++k) {
        float* out = &fb.rgba[4 * fb.index(px[k], py[k])];
        const Rgb mean = finite_non_negative(inv * sum[k]);
        out[0] = mean.r;
        out[1] = mean.g;
        out[2] = mean.b;
        out[3] = float(covered[k]) * inv;
      }
    }
  }
}

// Walks the window [x0, x1) x [y0, y1) of the image in the renderer's tiles, calling
// visit(tx0, ty0, tx1, ty1) per tile in parallel; `on_tile` after each.
template <class Visit>
void for_each_tile(int x0, int y0, int x1, int y1, const std::function<void(size_t, size_t)>& on_tile,
                   Visit&& visit) {
  const int tiles_x = (x1 - x0 + tile_size - 1) / tile_size;
  const int tiles_y = (y1 - y0 + tile_size - 1) / tile_size;
  const size_t total = size_t(tiles_x) * size_t(tiles_y);
  std::atomic<size_t> done{0};
  tbb::parallel_for(tbb::blocked_range2d<int>(0, tiles_y, 1, 0, tiles_x, 1), [&](const tbb::blocked_range2d<int>& r) {
    for (int ty = r.rows().begin(); ty < r.rows().end(); ++ty)
      for (int tx = r.cols().begin(); tx < r.cols().end(); ++tx) {
        visit(x0 + tx * tile_size, y0 + ty * tile_size, std::min(x0 + (tx + 1) * tile_size, x1),
              std::min(y0 + (ty + 1) * tile_size, y1));
        if (on_tile) on_tile(++done, total);
      }
  });
}

}  // namespace

double trace_only(const Scene& scene, const Accel& accel, int threads, RayMode mode) {
  const Camera& cam = scene.camera;
  const int n = scene.desc.supersample;
  std::atomic<uint64_t> hits_seen{0};  // the hits are counted, so the traversal is real work
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  const auto t0 = std::chrono::steady_clock::now();
  arena.execute([&] {
    for_each_tile(0, 0, cam.width, cam.height, {}, [&](int x0, int y0, int x1, int y1) {
      Vec3 dirs[Accel::packet_size];
      Hit hits[Accel::packet_size];
      int px[Accel::packet_size], py[Accel::packet_size];
      uint64_t seen = 0;
      for (int by = y0; by < y1; by += block)
        for (int bx = x0; bx < x1; bx += block) {
          const int count = block_pixels(bx, by, x1, y1, px, py);
          for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
              sample_rays(cam, px, py, count, i, j, n, dirs);
              accel.trace_packet(cam.eye, dirs, count, hits, mode);
              for (int k = 0; k < count; ++k) seen += hits[k].geom != Hit::miss;
            }
        }
      hits_seen += seen;
    });
  });
  return seconds_since(t0);
}

Crop tile_of(int width, int height, int i, int n) {
  const auto row = [&](int k) { return int(int64_t(height) * k / n); };
  return {0, row(i), width, row(i + 1)};
}

std::vector<uint32_t> first_primitive_ids(const Scene& scene) {
  std::vector<uint32_t> first;
  uint32_t next = 0;
  for (const Mesh& m : scene.meshes) {
    first.push_back(next);
    next += uint32_t(m.triangles.size());
  }
  first.push_back(next);  // the spheres
  return first;
}

Framebuffer render(const Scene& scene, const Accel& accel, const RenderOptions& options,
                   RenderTimes* times) {
  const KernelChoice kernel = choose_kernel(derive_features(scene, options.aovs), options.kernel);
  if (scene.desc.shading == ShadingMode::gouraud || scene.desc.shading == ShadingMode::phong)
    for (const Mesh& m : scene.meshes)
      if (m.normals.size() != m.positions.size())
        throw std::logic_error("render: " + m.source + " was prepared without vertex normals (VertexNormals::as_needed)");
  std::vector<std::string> light_names;
  for (const Light& l : scene.lights) light_names.push_back(l.name);
  const Crop crop = options.crop.value_or(Crop{0, 0, scene.camera.width, scene.camera.height});
  if (!(0 <= crop.x0 && crop.x0 < crop.x1 && crop.x1 <= scene.camera.width && 0 <= crop.y0 && crop.y0 < crop.y1 &&
        crop.y1 <= scene.camera.height))
    throw std::invalid_argument("render: the crop window must be a non-empty part of the image");
  Framebuffer fb(crop.x1 - crop.x0, crop.y1 - crop.y0, options.aovs, light_names);
  fb.x0 = crop.x0;
  fb.y0 = crop.y0;
  fb.full_width = scene.camera.width;
  fb.full_height = scene.camera.height;
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    // Dispatched once per frame: the batch kernel for the scene's terms, the tile loop
    // for its shading mode.
    const BatchKernel batch = kernel.generic ? nullptr : batch_kernel(kernel.terms);
    auto t0 = std::chrono::steady_clock::now();
    const Prepass pre = run_prepass(scene, fb.layer_set, batch);
    if (times) times->prepass_s = seconds_since(t0);

    t0 = std::chrono::steady_clock::now();
    const std::vector<uint32_t> first_id = first_primitive_ids(scene);
    const uint32_t sphere_geom = accel.sphere_geometry();
    if (kernel.generic) {
      const Shader shader(scene, pre, fb.layer_set, sphere_geom, options.aovs.n);
      for_each_tile(fb.x0, fb.y0, fb.x0 + fb.width, fb.y0 + fb.height, options.on_tile, [&](int x0, int y0, int x1, int y1) {
        render_tile(scene, accel, shader, first_id, x0, y0, x1, y1, fb);
      });
    } else {
      auto run = [&]<ShadingMode M>() {
        for_each_tile(fb.x0, fb.y0, fb.x0 + fb.width, fb.y0 + fb.height, options.on_tile, [&](int x0, int y0, int x1, int y1) {
          render_tile_specialised<M>(scene, accel, pre, batch, sphere_geom, first_id, x0, y0, x1, y1, fb);
        });
      };
      switch (kernel.shading) {
        case ShadingMode::none: run.template operator()<ShadingMode::none>(); break;
        case ShadingMode::flat: run.template operator()<ShadingMode::flat>(); break;
        case ShadingMode::gouraud: run.template operator()<ShadingMode::gouraud>(); break;
        case ShadingMode::phong: run.template operator()<ShadingMode::phong>(); break;
      }
    }
    if (times) {
      times->trace_shade_s = seconds_since(t0);
      times->kernel = kernel.name();
    }
  });
  return fb;
}

}  // namespace shadecast
