#include "shadecast/validate/validate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "shadecast/base/error.h"
#include "shadecast/trace/accel.h"
#include "shadecast/trace/render.h"

namespace shadecast {
namespace {

// Per pixel of the ray-cast image: mesh index + 1 (0 where no mesh was hit) and the
// triangle within the mesh; `sphere` marks the pixels of exact spheres.
void ray_ids(const Scene& scene, const Framebuffer& fb, std::vector<uint32_t>& mesh, std::vector<uint32_t>& tri,
             std::vector<uint8_t>& sphere) {
  std::vector<uint32_t> start = first_primitive_ids(scene);
  const uint32_t total = start.back();  // the first sphere's id
  start.pop_back();
  mesh.assign(fb.pixels(), 0);
  tri.assign(fb.pixels(), 0);
  sphere.assign(fb.pixels(), 0);
  for (size_t i = 0; i < fb.pixels(); ++i) {
    const uint32_t id = fb.id[i];
    if (id == Framebuffer::miss_id) continue;
    if (id >= total) {
      sphere[i] = 1;
      continue;
    }
    const size_t m = size_t(std::upper_bound(start.begin(), start.end(), id) - start.begin()) - 1;
    mesh[i] = uint32_t(m + 1);
    tri[i] = id - start[m];
  }
}

}  // namespace

ModeReport compare(const Scene& scene, const Framebuffer& ray, const RasterFrame& raster, std::string label) {
  ModeReport r;
  r.label = std::move(label);
  r.width = ray.width;
  r.height = ray.height;
  r.error.assign(ray.pixels(), -1.0f);
  std::vector<uint32_t> rmesh, rtri;
  std::vector<uint8_t> rsphere;
  ray_ids(scene, ray, rmesh, rtri, rsphere);
  const int w = ray.width, h = ray.height;
  auto at = [&](int x, int y) { return size_t(y) * size_t(w) + size_t(x); };
  // Is (x, y)'s 3x3 neighbourhood covered by mesh `m` in both images?
  auto interior = [&](int x, int y, uint32_t m) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int xx = x + dx, yy = y + dy;
        if (xx < 0 || yy < 0 || xx >= w || yy >= h) return false;
        if (rmesh[at(xx, yy)] != m || raster.mesh[at(xx, yy)] != m) return false;
      }
    return true;
  };
  // Does (x, y) touch a pixel that both renderers cover?
  auto near_covered = [&](int x, int y) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int xx = x + dx, yy = y + dy;
        if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
        if (rmesh[at(xx, yy)] != 0 && raster.mesh[at(xx, yy)] != 0) return true;
      }
    return false;
  };

  std::vector<float> errors;
  double sum2 = 0;
  size_t above = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = at(x, y);
      const uint32_t a = rmesh[i], b = raster.mesh[i];
      if (rsphere[i]) {
        ++r.sphere_pixels;
        continue;
      }
      if (a == 0 && b == 0) continue;
      if (b == 0) {
        ++(near_covered(x, y) ? r.only_ray_at_edge : r.only_ray_isolated);
        continue;
      }
      if (a == 0) {
        ++(near_covered(x, y) ? r.only_raster_at_edge : r.only_raster_isolated);
        continue;
      }
      if (a != b || !interior(x, y, a)) {
        ++r.edge_pixels;
        continue;
      }
      if (rtri[i] != raster.triangle[i]) {
        ++r.triangle_mismatch;
        continue;
      }
      float e = 0;
      for (int c = 0; c < 3; ++c) {
        const double d = double(ray.rgba[4 * i + c]) - double(raster.image.rgba[4 * i + c]);
        sum2 += d * d;
        e = std::max(e, float(std::fabs(d)));
      }
      r.error[i] = e;
      errors.push_back(e);
      above += e > 1e-3f;
    }
  r.compared = errors.size();
  if (!errors.empty()) {
    r.rmse = std::sqrt(sum2 / (3.0 * double(errors.size())));
    r.max_abs = *std::max_element(errors.begin(), errors.end());
    const size_t k = std::min(errors.size() - 1, size_t(std::ceil(0.999 * double(errors.size()))) - 1);
    std::nth_element(errors.begin(), errors.begin() + std::ptrdiff_t(k), errors.end());
    r.p999 = errors[k];
    r.fraction_above_1e3 = double(above) / double(errors.size());
  }
  return r;
}

void require_triangles(const Scene& scene) {
  if (scene.triangle_count() == 0)
    throw InputError(fmt::format("{}: no triangles to compare (validate rasterizes meshes; spheres are ray-traced "
                                 "only)",
                                 scene.path));
}

std::vector<ModeReport> validate(const Scene& scene, Rasterizer& raster, const RenderSettings& base,
                                 const ValidateOptions& options, std::string* skipped) {
  RenderSettings settings = base;
  // A rasterizer draws triangles: its quads are two, each interpolated on its own.
  settings.polygons = PolygonMode::triangles;
  settings.supersample = 1;  // both sample the pixel centres
  // Both look textures up bilinearly on the base level (docs/model.md, "Textures").
  settings.texture_filter = TextureFilter::bilinear;
  settings.threads = options.threads;
  settings.aovs = AovSet{};
  settings.aovs.id = true;
  settings.crop.reset();
  const Accel accel(scene);
  auto run = [&](std::string label, RasterPipeline pipeline) {
    RenderReport t;
    const Framebuffer ray = render(scene, accel, settings, &t);
    const RasterFrame frame = raster.render(scene, settings, pipeline);
    ModeReport r = compare(scene, ray, frame, std::move(label));
    r.ray_ms = (t.prepass_s + t.trace_shade_s) * 1e3;
    r.raster_ms = frame.ms;
    return r;
  };
  std::vector<ModeReport> out;
  for (ShadingMode m : options.modes) {
    settings.shading = m;
    out.push_back(run(to_string(m), RasterPipeline::shaders));
  }
  if (options.fixed_function) {
    // Mesa's fixed-function lighting is Gouraud with Blinn specular, perspective.
    settings.shading = ShadingMode::gouraud;
    settings.specular_model = SpecularModel::blinn;
    settings.interpolation = Interpolation::perspective;
    if (auto why = Rasterizer::fixed_function_limits(scene)) {
      if (skipped) *skipped = "fixed-function pipeline skipped: " + *why;
    } else {
      out.push_back(run("fixed-function gouraud (blinn)", RasterPipeline::fixed_function));
    }
  }
  return out;
}

std::string reports_json(const std::string& scene, const std::string& rasterizer, double max_error,
                         const std::vector<ModeReport>& reports, const std::string& skipped) {
  bool held = true;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const ModeReport& r : reports) {
    held = held && r.holds(max_error);
    list.push_back({{"mode", r.label},
                    {"held", r.holds(max_error)},
                    {"compared", r.compared},
                    {"max_abs", r.max_abs},
                    {"rmse", r.rmse},
                    {"p999", r.p999},
                    {"share_over_1e-3", r.fraction_above_1e3},
                    {"ray_only", {{"at_edge", r.only_ray_at_edge}, {"isolated", r.only_ray_isolated}}},
                    {"raster_only", {{"at_edge", r.only_raster_at_edge}, {"isolated", r.only_raster_isolated}}},
                    {"coverage_disagreement", r.disagreement()},
                    {"edge_pixels", r.edge_pixels},
                    {"triangle_mismatch", r.triangle_mismatch},
                    {"spheres", r.sphere_pixels},
                    {"ray_ms", r.ray_ms},
                    {"raster_ms", r.raster_ms}});
  }
  const nlohmann::ordered_json j{{"scene", scene},        {"rasterizer", rasterizer}, {"max_error", max_error},
                                 {"held", held},          {"skipped", skipped},       {"modes", list}};
  return j.dump(2) + "\n";
}

std::string format_reports(const std::vector<ModeReport>& reports) {
  std::string s = fmt::format("{:<31} {:>8} {:>10} {:>10} {:>10} {:>8} {:>15} {:>15} {:>6} {:>7} {:>8} {:>9}\n", "mode",
                              "compared", "max abs", "rmse", "p99.9", ">1e-3", "ray-only e/i", "raster-only e/i",
                              "edge", "tri-mm", "ray ms", "raster ms");
  for (const ModeReport& r : reports)
    s += fmt::format("{:<31} {:>8} {:>10.3g} {:>10.3g} {:>10.3g} {:>8.2g} {:>15} {:>15} {:>6} {:>7} {:>8.1f} {:>9.1f}\n",
                     r.label, r.compared, r.max_abs, r.rmse, r.p999, r.fraction_above_1e3,
                     fmt::format("{}/{}", r.only_ray_at_edge, r.only_ray_isolated),
                     fmt::format("{}/{}", r.only_raster_at_edge, r.only_raster_isolated), r.edge_pixels,
                     r.triangle_mismatch, r.ray_ms, r.raster_ms);
  return s;
}

}  // namespace shadecast
