#include "shadecast/validate/sheet.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <OpenImageIO/imagebufalgo.h>
#include <fmt/format.h>

#include "shadecast/trace/accel.h"
#include "shadecast/base/atomic_file.h"
#include "shadecast/io/image_io.h"
#include "shadecast/trace/render.h"

namespace shadecast {
namespace {

constexpr int label_height = 26;
constexpr int gap = 4;

struct Panel {
  OIIO::ImageBuf image;  // sRGB-encoded RGB, float
  SheetPanel info;
};

struct Panels {
  std::vector<Panel> panels;
  std::string title;  // one line above them all
};

// The display form of linear RGB values: clamped and sRGB-encoded.
OIIO::ImageBuf display(int w, int h, const std::function<Rgb(size_t)>& pixel) {
  OIIO::ImageBuf buf(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT));
  std::vector<float> data(size_t(w) * h * 3);
  for (size_t i = 0; i < size_t(w) * h; ++i) {
    const Rgb c = pixel(i);
    data[3 * i] = srgb_encode(c.r);
    data[3 * i + 1] = srgb_encode(c.g);
    data[3 * i + 2] = srgb_encode(c.b);
  }
  buf.set_pixels(buf.roi(), OIIO::TypeDesc::FLOAT, data.data());
  return buf;
}

Rgb rgb_at(const Framebuffer& fb, size_t i) { return {fb.rgba[4 * i], fb.rgba[4 * i + 1], fb.rgba[4 * i + 2]}; }

struct Timed {
  Framebuffer fb;
  double ms;
};

Timed render_mode(Scene& scene, const Accel& accel, ShadingMode mode, int supersample, AovSet aovs,
                  int threads) {
  scene.desc.shading = mode;
  scene.desc.supersample = supersample;
  RenderOptions o;
  o.threads = threads;
  o.aovs = aovs;
  RenderTimes t;
  Framebuffer fb = render(scene, accel, o, &t);
  return {std::move(fb), (t.prepass_s + t.trace_shade_s) * 1e3};
}

Panels mode_panels(Scene& scene, const Accel& accel, const SheetOptions& o) {
  std::vector<Panel> panels;
  const int ss = scene.desc.supersample;
  for (ShadingMode m : o.modes) {
    const Timed r = render_mode(scene, accel, m, ss, {}, o.threads);
    Panel p{display(r.fb.width, r.fb.height, [&](size_t i) { return rgb_at(r.fb, i); }), {}};
    p.info.frame_ms = r.ms;
    p.info.label = fmt::format("{} | {} tris | {:.1f} ms", to_string(m), scene.triangle_count(), r.ms);
    panels.push_back(std::move(p));
  }
  return {std::move(panels), fmt::format("{}: shading modes (time per frame: pre-pass + trace + shade)", scene.desc.path)};
}

Panels term_panels(Scene& scene, const Accel& accel, const SheetOptions& o) {
  AovSet aovs;
  aovs.ambient = aovs.diffuse = aovs.specular = true;
  const ShadingMode mode = scene.desc.shading;
  const Timed r = render_mode(scene, accel, mode, scene.desc.supersample, aovs, o.threads);
  const Framebuffer& fb = r.fb;
  const size_t k = fb.layer_set.count();
  std::vector<Panel> panels;
  const char* names[] = {"ambient", "diffuse", "specular"};
  for (size_t t = 0; t < 3; ++t) {
    Panel p{display(fb.width, fb.height, [&](size_t i) { return fb.layers[i * k + t]; }), {}};
    p.info.label = fmt::format("{} ({})", names[t], to_string(mode));
    panels.push_back(std::move(p));
  }
  Panel final{display(fb.width, fb.height, [&](size_t i) { return rgb_at(fb, i); }), {}};
  final.info.frame_ms = r.ms;
  final.info.label = fmt::format("final | {} tris | {:.1f} ms", scene.triangle_count(), r.ms);
  panels.push_back(std::move(final));
  return {std::move(panels), fmt::format("{}: ambient + diffuse + specular = final ({} shading)", scene.desc.path,
                                         to_string(mode))};
}

Panels error_panels(Scene& scene, const Accel& accel, const SheetOptions& o) {
  const int ss = scene.desc.supersample;
  const Timed ref = render_mode(scene, accel, ShadingMode::phong, std::max(4, ss), {}, o.threads);
  std::vector<Timed> runs;
  std::vector<std::vector<float>> errors;
  float scale = 0;
  for (ShadingMode m : o.modes) {
    runs.push_back(render_mode(scene, accel, m, ss, {}, o.threads));
    const Framebuffer& fb = runs.back().fb;
    std::vector<float> e(fb.pixels(), 0.0f);
    for (size_t i = 0; i < fb.pixels(); ++i) {
      // Only where both cover the pixel fully: silhouettes are coverage, not shading.
      if (fb.rgba[4 * i + 3] < 1 || ref.fb.rgba[4 * i + 3] < 1) continue;
      for (int c = 0; c < 3; ++c) e[i] = std::max(e[i], std::fabs(fb.rgba[4 * i + c] - ref.fb.rgba[4 * i + c]));
      scale = std::max(scale, e[i]);
    }
    errors.push_back(std::move(e));
  }
  std::vector<Panel> panels;
  for (size_t k = 0; k < runs.size(); ++k) {
    const Framebuffer& fb = runs[k].fb;
    double sum2 = 0, worst = 0;
    size_t n = 0;
    OIIO::ImageBuf err(OIIO::ImageSpec(fb.width, fb.height, 1, OIIO::TypeDesc::FLOAT));
    std::vector<float> norm(fb.pixels());
    for (size_t i = 0; i < fb.pixels(); ++i) {
      // Square-root scale: the error's peak sits in the highlight, and a linear map
      // would hide the Mach bands and facet edges around it.
      norm[i] = scale > 0 ? std::sqrt(errors[k][i] / scale) : 0.0f;
      if (fb.rgba[4 * i + 3] < 1 || ref.fb.rgba[4 * i + 3] < 1) continue;
      sum2 += double(errors[k][i]) * errors[k][i];
      worst = std::max(worst, double(errors[k][i]));
      ++n;
    }
    err.set_pixels(err.roi(), OIIO::TypeDesc::FLOAT, norm.data());
    Panel p{OIIO::ImageBufAlgo::color_map(err, 0, "inferno"), {}};
    p.info.frame_ms = runs[k].ms;
    p.info.rmse = n ? std::sqrt(sum2 / double(n)) : 0;
    p.info.max_error = worst;
    p.info.label = fmt::format("{} | rmse {:.4f} | max {:.3f}", to_string(o.modes[k]), p.info.rmse, worst);
    panels.push_back(std::move(p));
  }
  return {std::move(panels),
          fmt::format("{}: max_RGB |mode - Phong at {}x{} supersampling| on covered pixels; square-root colour "
                      "scale, white = {:.3f}",
                      scene.desc.path, std::max(4, ss), std::max(4, ss), scale)};
}

// Font size for `text` to fit `width` pixels (DejaVu Sans averages about 0.55 em a character).
int font_size_for(const std::string& text, int width) {
  return std::clamp(int(width / (0.56 * double(std::max<size_t>(text.size(), 1)))), 9, 18);
}

}  // namespace

std::vector<SheetPanel> make_sheet(Scene& scene, const SheetOptions& options, const std::string& path) {
  const SceneDesc saved = scene.desc;
  const Accel accel(scene);  // one BVH for every panel
  Panels made = options.kind == SheetKind::modes ? mode_panels(scene, accel, options)
               : options.kind == SheetKind::terms ? term_panels(scene, accel, options)
                                                  : error_panels(scene, accel, options);
  scene.desc = saved;
  std::vector<Panel>& panels = made.panels;

  const int w = scene.camera.width, h = scene.camera.height;
  const int n = int(panels.size());
  const int width = n * w + (n + 1) * gap;
  const int top = label_height + gap;  // the title strip
  OIIO::ImageBuf sheet(OIIO::ImageSpec(width, top + h + label_height + 2 * gap, 3, OIIO::TypeDesc::FLOAT));
  const float dark[] = {0.12f, 0.12f, 0.12f};
  OIIO::ImageBufAlgo::fill(sheet, dark);
  const float white[] = {1, 1, 1};
  auto text = [&](int x, int y, const std::string& s, int room) {
    if (!OIIO::ImageBufAlgo::render_text(sheet, x, y, s, font_size_for(s, room), options.font, white))
      throw std::runtime_error(fmt::format("{}: cannot draw labels: {} (install fonts-dejavu-core)", path,
                                           sheet.geterror()));
  };
  text(gap + 4, label_height - 6, made.title, width - 8);
  for (int k = 0; k < n; ++k) {
    const int x = gap + k * (w + gap);
    OIIO::ImageBufAlgo::paste(sheet, x, top, 0, 0, panels[k].image);
    text(x + 4, top + h + label_height - 6, panels[k].info.label, w - 8);
  }
  write_atomically(path, [&](const std::string& tmp) {
    if (!sheet.write(tmp, OIIO::TypeDesc::UINT8))
      throw std::runtime_error(fmt::format("{}: cannot write sheet: {}", path, sheet.geterror()));
  });
  std::vector<SheetPanel> out;
  for (const Panel& p : panels) out.push_back(p.info);
  return out;
}

}  // namespace shadecast
