// The cost of texture maps (bench/RESULTS.md, "Textured Phong"): the 1M-triangle
// sphere at 1920 x 1080 under Phong, untextured and with a 4096 x 4096 8-bit sRGB
// map_Kd under each texture filter (trilinear and one-level MIP lookups with
// ray-differential footprints, and bilinear on the base level), against the
// Embree-only floor, on one thread and on all, and the texture cache's memory.
//
//   build/bench/textured [--out FILE] [--repeats R] [--smoke]
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <span>

#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <OpenImageIO/imageio.h>

#include "bench_util.h"
#include "image_error.h"
#include "scene/mesh_generator.h"
#include "scene/texture_plugin.h"
#include "trace/accel.h"
#include "trace/render.h"

using namespace shadecast;

namespace {

// A side x side map of smooth colour bands with noise (detail at every scale, so the
// MIP levels are not all one colour).
void write_map(const std::string& path, int side) {
  std::mt19937 rng(1);
  std::vector<unsigned char> rgb(size_t(side) * side * 3);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      for (int c = 0; c < 3; ++c)
        rgb[(size_t(y) * side + x) * 3 + c] =
            static_cast<unsigned char>(128 + 60 * std::sin(0.01 * (x + 37 * c)) * std::cos(0.013 * y) + rng() % 60);
  auto out = OIIO::ImageOutput::create(path);
  out->open(path, OIIO::ImageSpec(side, side, 3, OIIO::TypeDesc::UINT8));
  out->write_image(OIIO::TypeDesc::UINT8, rgb.data());
  out->close();
}

// The benchmark sphere with (u, v) from its positions, u = atan2(z, x) / 2 pi + 1/2,
// v = 1 - acos(y) / pi, and one material whose map_Kd is `map`.
MeshSource textured_sphere(const std::string& map) {
  return [map](const ObjectDesc& o) {
    Mesh m = make_uv_sphere(std::stoul(o.mesh_path.substr(o.mesh_path.find(':') + 1)), 1.0f);
    for (const Vec3& p : m.positions)
      m.uvs.push_back({float(std::atan2(p.z, p.x) / (2 * 3.14159265358979) + 0.5),
                       float(1 - std::acos(std::clamp(double(p.y), -1.0, 1.0)) / 3.14159265358979)});
    m.materials.assign(1, Material{{1, 1, 1}, {0.7f, 0.3f, 0.2f}, {0.5f, 0.5f, 0.5f}, 50});
    std::fill(m.material_ids.begin(), m.material_ids.end(), 0u);
    MaterialMaps maps;
    maps.kd.texture = 0;
    m.material_maps.assign(1, maps);
    m.textures.push_back({map, "bench.mtl", 1, "map_Kd"});
    return m;
  };
}

// The process's CPU time in ms (every thread, user and system).
double cpu_ms() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return (double(u.ru_utime.tv_sec) + double(u.ru_stime.tv_sec)) * 1e3 +
         (double(u.ru_utime.tv_usec) + double(u.ru_stime.tv_usec)) * 1e-3;
}

// A frame's median wall and CPU time over `repeats` runs of f(): on a machine shared
// with other work the wall time follows their load; the CPU time much less.
struct FrameCost {
  double wall, cpu;
};
template <class F>
FrameCost median_cost(int repeats, F&& f) {
  std::vector<double> cpu;
  const double wall = bench::median_ms(repeats, [&] {
    const double c0 = cpu_ms();
    f();
    cpu.push_back(cpu_ms() - c0);
  });
  return {wall, bench::median(cpu)};
}

struct Filter {
  const char* row;
  TextureFilter filter;
};

// How far each filter is from the pixel's mean: the frame at a quarter of the size,
// where the map is minified to about 7 texels a pixel, against the same frame through
// the base level at 16 x 16 samples a pixel (the mean of 256 bilinear lookups: the
// texture's box filter over the pixel, and the light's). The untextured frame against
// its own 16 x 16 is the part of that error the light alone makes.
void filter_errors(const Scene& plain, const Accel& plain_bvh, const Scene& textured, const Accel& tex_bvh,
                   std::span<const Filter> filters, bool smoke, bench::Report& emit) {
  RenderSettings s = plain.settings;
  s.shading = ShadingMode::phong;
  s.camera.width /= 4, s.camera.height /= 4;
  RenderSettings truth_settings = s;
  truth_settings.supersample = smoke ? 2 : 16;
  truth_settings.texture_filter = TextureFilter::no_mip;
  const Framebuffer plain_truth = render(plain, plain_bvh, truth_settings);
  const Framebuffer tex_truth = render(textured, tex_bvh, truth_settings);
  emit("### Error against the pixel's mean ({} x {}, against {} x {} samples a pixel through the base level)\n\n"
       "| frame | RMSE | max | pixels |\n|---|---|---|---|\n",
       s.camera.width, s.camera.height, truth_settings.supersample, truth_settings.supersample);
  auto row = [&](const char* name, const bench::ImageError& e) {
    emit("| {} | {:.2e} | {:.2e} | {} |\n", name, e.rmse, e.max, e.compared);
  };
  row("Phong, untextured (the light's own error at one sample)", bench::compare(render(plain, plain_bvh, s), plain_truth));
  for (const Filter& f : filters) {
    RenderSettings st = s;
    st.texture_filter = f.filter;
    row(f.row, bench::compare(render(textured, tex_bvh, st), tex_truth));
  }
  emit("\n");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"textured Phong against untextured and the floor"};
  std::string out_path;
  int repeats = 5;
  bool smoke = false;
  bench::add_harness_options(app, &out_path, repeats, smoke);
  CLI11_PARSE(app, argc, argv);
  use_texture_opener(&open_oiio_textures);
  const size_t tris = smoke ? 2000 : 1000000;
  const int w = smoke ? 64 : 1920, h = smoke ? 36 : 1080, side = smoke ? 64 : 4096;
  if (smoke) repeats = 1;
  const std::string map = (std::filesystem::temp_directory_path() / fmt::format("shadecast-bench-map-{}.png", side)).string();
  write_map(map, side);

  bench::Report emit;
  emit("## Textured Phong ({} x {}, {} triangles, a {} x {} map_Kd)\n\n", w, h, tris, side, side);
  emit("Machine: {}. `build/bench/textured{}`, median of {} frames each.\n\n", bench::machine(),
       smoke ? " --smoke" : "", repeats);

  SceneDesc plain_desc = bench::sphere_scene(tris, w, h, "textured");
  const Scene plain = prepare_scene(plain_desc, bench::uv_sphere_source());
  SceneDesc tex_desc = plain_desc;
  tex_desc.objects[0].material.reset();  // the source's material, with its map
  const Scene textured = prepare_scene(tex_desc, textured_sphere(map));
  const Accel plain_bvh(plain), tex_bvh(textured);
  // The frames, each on one thread and on all: the texture system's lookups share state
  // between threads (the file's "recently used" flag, written on every lookup), so the
  // ratio to the untextured frame can grow with the threads.
  const Filter filters[] = {{"Phong, map_Kd, trilinear MIP-mapped (images, the default)", TextureFilter::trilinear},
                            {"Phong, map_Kd, bilinear on one MIP level (`--texture-filter bilinear`)", TextureFilter::bilinear},
                            {"Phong, map_Kd, bilinear on the base level (`no_mip`: validate)", TextureFilter::no_mip}};
  bool met = true;
  for (const int threads : {1, 0}) {
    RenderSettings s = plain.settings;
    s.shading = ShadingMode::phong;
    s.threads = threads;
    render(plain, plain_bvh, s);  // warm up
    const FrameCost floor = median_cost(repeats, [&] { trace_only(plain, plain_bvh, s); });
    const FrameCost untextured = median_cost(repeats, [&] { render(plain, plain_bvh, s); });
    emit("### {}\n\n| frame | ms | / untextured | / floor | CPU ms | / untextured, CPU |\n|---|---|---|---|---|---|\n",
         threads == 1 ? "One thread" : "All threads");
    auto row = [&](const char* name, FrameCost c) {
      emit("| {} | {:.1f} | {:.2f} | {:.2f} | {:.1f} | {:.2f} |\n", name, c.wall, c.wall / untextured.wall,
           c.wall / floor.wall, c.cpu, c.cpu / untextured.cpu);
    };
    row("floor (Embree only)", floor);
    row("Phong, untextured (the specialised kernel)", untextured);
    for (const Filter& f : filters) {
      RenderSettings st = s;
      st.texture_filter = f.filter;
      render(textured, tex_bvh, st);  // warm up: the cache reads its tiles
      const FrameCost c = median_cost(repeats, [&] { render(textured, tex_bvh, st); });
      row(f.row, c);
      if (f.filter == TextureFilter::trilinear) met = met && c.wall <= 2 * untextured.wall;
    }
    emit("\n");
  }
  filter_errors(plain, plain_bvh, textured, tex_bvh, filters, smoke, emit);
  const double cache_mb = double(textured.texture_sampler->memory_bytes()) / (1 << 20);
  emit("Target: textured (the default filter) at most 2x the untextured frame: {}. Texture memory after the frames: "
       "{:.0f} MiB (the linearised base level, {} x {} x 3 floats = {:.0f} MiB, and the cache's tiles and MIP "
       "levels).\n",
       met ? "met" : "NOT met", cache_mb, side, side, double(side) * side * 12 / (1 << 20));
  if (!out_path.empty()) std::ofstream(out_path) << emit.text;
  std::filesystem::remove(map);
  return 0;
}
