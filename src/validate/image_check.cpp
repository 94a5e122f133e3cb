#include "shadecast/validate/image_check.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "shadecast/base/error.h"
#include "shadecast/io/image_formats.h"
#include "shadecast/trace/accel.h"
#include "shadecast/trace/render.h"

namespace shadecast {
namespace {

enum class Kind : uint8_t { interior, interior_edge, highlight, spot_edge };
const char* kind_name(Kind k) {
  switch (k) {
    case Kind::interior_edge: return "interior edge";
    case Kind::highlight: return "highlight";
    case Kind::spot_edge: return "spot edge";
    default: return "interior";
  }
}

// Per pixel of a render: mesh index + 1 (0: no mesh), the triangle within it, and
// whether an exact sphere was hit.
struct Ids {
  std::vector<uint32_t> mesh, tri;
  std::vector<uint8_t> sphere;
};

Ids ids_of(const Scene& scene, const Framebuffer& fb) {
  std::vector<uint32_t> start = first_primitive_ids(scene);
  const uint32_t spheres = start.back();
  start.pop_back();
  Ids out;
  out.mesh.assign(fb.pixels(), 0);
  out.tri.assign(fb.pixels(), 0);
  out.sphere.assign(fb.pixels(), 0);
  for (size_t i = 0; i < fb.pixels(); ++i) {
    const uint32_t id = fb.id[i];
    if (id == Framebuffer::miss_id) continue;
    if (id >= spheres) {
      out.sphere[i] = 1;
      continue;
    }
    const size_t m = size_t(std::upper_bound(start.begin(), start.end(), id) - start.begin()) - 1;
    out.mesh[i] = uint32_t(m + 1);
    out.tri[i] = id - start[m];
  }
  return out;
}

// The settings every reference render shares: the pixel centres, one sample, the
// whole frame, the id AOV, and every triangle its own polygon (what a rasterizer draws).
RenderSettings reference_settings(RenderSettings s, int threads) {
  s.polygons = PolygonMode::triangles;
  s.supersample = 1;
  s.crop.reset();
  s.aovs = AovSet{};
  s.aovs.id = true;
  s.threads = threads;
  return s;
}

Framebuffer render_copy(const Scene& scene, const RenderSettings& settings) {
  const Accel accel(scene);
  return render(scene, accel, settings);
}

// How the image's encoding is mirrored on the reference.
struct Encoding {
  Tolerances t;
  float prep(float v) const { return t.reference_clamped ? std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f) : v; }
  // What the encoding may move a linear value `v` (already prepared) by.
  double allowance(float v) const {
    double q = 0;
    if (t.code_bits > 0) {
      const double codes = t.quantisation_codes / (std::ldexp(1.0, t.code_bits) - 1.0);
      const float e = srgb_encode(v);
      const double up = double(srgb_decode(float(std::min(1.0, e + codes)))) - v;
      const double down = double(v) - srgb_decode(float(std::max(0.0, e - codes)));
      q = std::max(up, down);
    }
    return q + std::fabs(double(v)) * t.half_ulp;
  }
};

double rgb_max(Rgb c) { return std::max({c.r, c.g, c.b}); }
Rgb rgb_at(const std::vector<float>& rgba, size_t i) { return {rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2]}; }

}  // namespace

double ImageCheck::coverage_disagreement() const {
  const double bad =
      double(only_reference_at_edge + only_reference_isolated + only_image_at_edge + only_image_isolated);
  return bad > 0 ? bad / (bad + double(judged + silhouette + tie_breaks)) : 0.0;
}

ImageCheck check_image(const Scene& scene, const RenderSettings& given, const ImageFile& image,
                       const std::string& image_path, const ImageCheckOptions& options) {
  const RenderSettings settings = reference_settings(given, options.threads);
  const int w = settings.camera.width, h = settings.camera.height;
  if (!std::isfinite(options.max_error) || !(options.max_error >= 0))
    throw InputError(fmt::format("max_error: must be a finite number >= 0 (got {})", options.max_error));
  if (w < 3 || h < 3)  // a pixel is judged with its 8 neighbours: a smaller frame judges none
    throw InputError(fmt::format("{}: renders {} x {} pixels; an image is judged at 3 x 3 pixels or more", scene.path,
                                 w, h));
  if (image.channels < 3)
    throw InputError(fmt::format("{}: {} channel(s); expected RGB or RGBA", image_path, image.channels));
  if (image.width != w || image.height != h)
    throw InputError(fmt::format("{}: {} x {} pixels, but {} renders {} x {} (its camera's width and height)",
                                 image_path, image.width, image.height, scene.path, w, h));

  ImageCheck c;
  c.scene = scene.path;
  c.image = image_path;
  c.mode = to_string(settings.shading);
  if (settings.shading == ShadingMode::flat) c.mode += fmt::format(" ({})", to_string(settings.specular_model));
  if (settings.shading == ShadingMode::gouraud || settings.shading == ShadingMode::phong)
    c.mode += fmt::format(" ({}, {})", to_string(settings.specular_model), to_string(settings.interpolation));
  c.width = w;
  c.height = h;
  // A NaN or infinite value anywhere in the image is an error of infinite size: NaN
  // compared as nothing ("max 0 ... held" for 20 NaN pixels).
  for (size_t i = 0; i < size_t(w) * size_t(h); ++i)
    c.nonfinite_pixels += !(std::isfinite(image.rgba[4 * i]) && std::isfinite(image.rgba[4 * i + 1]) &&
                            std::isfinite(image.rgba[4 * i + 2]) && std::isfinite(image.rgba[4 * i + 3]));
  c.file = image;
  c.file.rgba.clear();
  c.file.rgba.shrink_to_fit();

  Encoding enc;
  Tolerances& t = enc.t;
  t.max_error = options.max_error;
  if (!image.is_float) {
    t.code_bits = image.bits;
    t.quantisation_codes = image.jpeg ? 6.5 : 0.5;
    t.reference_clamped = true;
  } else if (image.bits == 16) {
    t.half_ulp = std::ldexp(1.0, -11);
  }
  t.allowed_fraction = image.jpeg ? 0.01 : 0.0;
  t.coverage = image.has_alpha ? "alpha" : "background";
  c.tolerances = t;

  // The reference, and 16 renders moved by 1/1024 and 1/128 pixel in 8 directions: at a
  // pixel centre on (or, after a rasterizer's vertex snapping, near) a shared edge, one
  // of them sees the other triangle.
  RenderSettings ref_settings = settings;
  ref_settings.aovs.p = true;
  ref_settings.aovs.specular = true;  // the highlight class
  const Accel accel(scene);
  const Framebuffer ref = render(scene, accel, ref_settings);
  const Ids ids = ids_of(scene, ref);
  std::vector<Framebuffer> shifted;
  for (const double r : {t.tie_break_shift, t.tie_break_snap})
    for (int k = 0; k < 8; ++k) {
      RenderSettings s = settings;
      s.sample_offset_x = float(r * std::cos(k * std::numbers::pi / 4));
      s.sample_offset_y = float(r * std::sin(k * std::numbers::pi / 4));
      shifted.push_back(render(scene, accel, s));
    }

  auto at = [&](int x, int y) { return size_t(y) * size_t(w) + size_t(x); };
  const Rgb bg{enc.prep(scene.background.r), enc.prep(scene.background.g), enc.prep(scene.background.b)};
  // Is a prepared colour the background, within what the bound and encoding allow?
  auto is_background = [&](Rgb v) {
    for (int k = 0; k < 3; ++k) {
      const float b = k == 0 ? bg.r : k == 1 ? bg.g : bg.b;
      const float x = k == 0 ? v.r : k == 1 ? v.g : v.b;
      if (std::fabs(double(x) - b) > t.max_error + enc.allowance(b)) return false;
    }
    return true;
  };
  std::vector<uint8_t> img_cov(ref.pixels());
  for (size_t i = 0; i < ref.pixels(); ++i)
    img_cov[i] = image.has_alpha ? image.rgba[4 * i + 3] > 0.5f : !is_background(rgb_at(image.rgba, i));
  if (!image.has_alpha) {
    size_t covered = 0, like_bg = 0;
    for (size_t i = 0; i < ref.pixels(); ++i) {
      if (ids.mesh[i] == 0) continue;
      ++covered;
      const Rgb v = rgb_at(ref.rgba, i);
      like_bg += is_background({enc.prep(v.r), enc.prep(v.g), enc.prep(v.b)});
    }
    if (covered > 0 && double(like_bg) > 0.01 * double(covered))
      throw InputError(fmt::format(
          "{}: has no alpha channel, and the scene's background colour ({:g}, {:g}, {:g}) is also the colour of {} "
          "of the {} pixels the scene covers, so coverage cannot be told from it: write RGBA (alpha = coverage)",
          image_path, scene.background.r, scene.background.g, scene.background.b, like_bg, covered));
  }
  auto covered_by_both = [&](int x, int y) {
    return (ids.mesh[at(x, y)] != 0 || ids.sphere[at(x, y)]) && img_cov[at(x, y)];
  };
  auto near_both = [&](int x, int y) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int xx = x + dx, yy = y + dy;
        if (xx >= 0 && yy >= 0 && xx < w && yy < h && covered_by_both(xx, yy)) return true;
      }
    return false;
  };
  auto interior = [&](int x, int y, uint32_t m) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int xx = x + dx, yy = y + dy;
        if (xx < 0 || yy < 0 || xx >= w || yy >= h) return false;
        if (ids.mesh[at(xx, yy)] != m || !img_cov[at(xx, yy)]) return false;
      }
    return true;
  };
  // Inside each cone spot's cone, per pixel (for the spot edge class).
  std::vector<uint32_t> cones(ref.pixels(), 0);
  for (size_t i = 0; i < ref.pixels(); ++i) {
    if (ids.mesh[i] == 0) continue;
    const Vec3 p = to_float(to_double(ref.position[i]) - scene.origin);
    for (size_t l = 0; l < scene.lights.size() && l < 32; ++l) {
      const Light& L = scene.lights[l];
      if (L.type != LightType::spot || !L.has_cone) continue;
      const Vec3 d = normalize(p - L.position);
      if (dot(d, L.axis) > 0 && 1.0f - dot(d, L.axis) <= L.one_minus_cos_cutoff) cones[i] |= 1u << l;
    }
  }
  const size_t nl = ref.layer_set.count();

  // One judged pixel: the largest channel difference and its excess over the bound.
  auto judge = [&](Rgb r, Rgb v) {
    double err = 0, excess = -1e30;
    for (int k = 0; k < 3; ++k) {
      const float a = enc.prep(k == 0 ? r.r : k == 1 ? r.g : r.b);
      const float b = k == 0 ? v.r : k == 1 ? v.g : v.b;
      const double d = std::isfinite(b) ? std::fabs(double(a) - double(b)) : HUGE_VAL;
      err = std::max(err, d);
      excess = std::max(excess, d - enc.allowance(a) - t.max_error);
    }
    return std::pair{err, excess};
  };

  c.error.assign(ref.pixels(), -1.0f);
  std::vector<float> errors;
  struct Judged {
    double excess;
    size_t i;
    Kind kind;
    Rgb reference;
  };
  std::vector<Judged> judged;
  double sum2 = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = at(x, y);
      const uint32_t m = ids.mesh[i];
      const Rgb theirs = rgb_at(image.rgba, i);
      if (ids.sphere[i]) {
        ++c.sphere_pixels;
        continue;
      }
      const bool rc = m != 0, ic = img_cov[i];
      if (!rc && !ic) continue;
      if (!rc || !ic) {
        const bool edge = near_both(x, y);
        ++(rc ? (edge ? c.only_reference_at_edge : c.only_reference_isolated)
              : (edge ? c.only_image_at_edge : c.only_image_isolated));
        if (c.coverage.size() < 8) {
          const Rgb r = rgb_at(ref.rgba, i);
          c.coverage.push_back({x, y, rgb_max({std::fabs(r.r - theirs.r), std::fabs(r.g - theirs.g), std::fabs(r.b - theirs.b)}),
                                0, edge ? "silhouette" : "background", r, theirs});
        }
        continue;
      }
      if (!interior(x, y, m)) {
        ++c.silhouette;
        continue;
      }
      Kind kind = Kind::interior;
      // An interior edge: a triangle edge passes within the tie-break distance of the centre.
      bool edge = false;
      for (const Framebuffer& s : shifted) edge = edge || s.id[i] != ref.id[i];
      bool cone_edge = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) cone_edge = cone_edge || cones[at(x + dx, y + dy)] != cones[i];
      const Rgb r = rgb_at(ref.rgba, i);
      const Rgb spec = nl >= 3 ? ref.layers[i * nl + 2] : Rgb{};
      if (edge) kind = Kind::interior_edge;
      else if (cone_edge) kind = Kind::spot_edge;
      else if (rgb_max(spec) > 1e-3 && rgb_max(spec) >= 0.1 * rgb_max(r)) kind = Kind::highlight;

      auto [err, excess] = judge(r, theirs);
      if (excess > 0) {  // the other triangle's value, where the centre lies on a shared edge
        for (const Framebuffer& s : shifted) {
          if (s.id[i] == ref.id[i] || s.id[i] == Framebuffer::miss_id) continue;
          const auto [e2, x2] = judge(rgb_at(s.rgba, i), theirs);
          if (x2 <= 0) {
            excess = x2;
            break;
          }
        }
        if (excess <= 0) {
          ++c.tie_breaks;
          continue;
        }
      }
      c.interior_edge += kind == Kind::interior_edge;
      c.spot_edge += kind == Kind::spot_edge;
      c.highlight += kind == Kind::highlight;
      c.error[i] = float(err);
      errors.push_back(float(err));
      judged.push_back({excess, i, kind, r});
      for (int k = 0; k < 3; ++k) {
        const double d = double(enc.prep(k == 0 ? r.r : k == 1 ? r.g : r.b)) - (k == 0 ? theirs.r : k == 1 ? theirs.g : theirs.b);
        sum2 += d * d;
      }
      c.over_1e3 += err > 1e-3;
      c.over_255 += err > 1.0 / 255;
      c.over_bound += excess > 0;
    }
  c.judged = errors.size();
  if (!errors.empty()) {
    const double n = double(errors.size());
    c.rmse = std::sqrt(sum2 / (3.0 * n));
    c.max_abs = *std::max_element(errors.begin(), errors.end());
    const size_t k = std::min(errors.size() - 1, size_t(std::ceil(0.999 * n)) - 1);
    std::nth_element(errors.begin(), errors.begin() + std::ptrdiff_t(k), errors.end());
    c.p999 = errors[k];
    c.share_over_1e3 = double(c.over_1e3) / n;
    c.share_over_255 = double(c.over_255) / n;
    c.share_over_bound = double(c.over_bound) / n;
    const size_t top = std::min<size_t>(10, judged.size());
    std::partial_sort(judged.begin(), judged.begin() + std::ptrdiff_t(top), judged.end(),
                      [](const Judged& a, const Judged& b) { return a.excess > b.excess; });
    c.worst_excess = judged[0].excess;
    for (size_t j = 0; j < top; ++j) {
      const Judged& p = judged[j];
      c.worst.push_back({int(p.i % size_t(w)), int(p.i / size_t(w)), c.error[p.i], p.excess, kind_name(p.kind),
                         p.reference, rgb_at(image.rgba, p.i)});
    }
  }
  const bool within = t.allowed_fraction > 0 ? c.share_over_bound <= t.allowed_fraction : c.over_bound == 0;
  if (c.nonfinite_pixels > 0) c.max_abs = c.rmse = c.worst_excess = HUGE_VAL;
  c.held = c.judged > 0 && within && c.coverage_disagreement() <= t.coverage_disagreement && c.nonfinite_pixels == 0;
  if (c.held || !options.diagnose || c.nonfinite_pixels > 0) return c;  // NaN is no renderer's slip to name

  // The diagnosis: the image (RGB; the background where its alpha says uncovered)
  // against renders under each hypothesis, over the pixels inside the meshes.
  std::vector<float> theirs(ref.pixels() * 3);
  for (size_t i = 0; i < ref.pixels(); ++i) {
    const bool bg_px = image.has_alpha && !img_cov[i];
    const Rgb v = bg_px ? bg : rgb_at(image.rgba, i);
    theirs[3 * i] = v.r, theirs[3 * i + 1] = v.g, theirs[3 * i + 2] = v.b;
  }
  // Over the same pixels for every hypothesis: those inside a mesh in the reference (3x3
  // by one mesh, no triangle edge within the tie-break distance), whatever the image
  // covers there. A few pixels covered by one renderer only would otherwise outweigh a
  // shading slip, and a slip can move the background colour the coverage is told from.
  std::vector<uint8_t> inside(ref.pixels(), 0);
  for (int y = 1; y + 1 < h; ++y)
    for (int x = 1; x + 1 < w; ++x) {
      const size_t i = at(x, y);
      const uint32_t m = ids.mesh[i];
      bool ok = m != 0;
      for (int dy = -1; dy <= 1 && ok; ++dy)
        for (int dx = -1; dx <= 1; ++dx) ok = ok && ids.mesh[at(x + dx, y + dy)] == m;
      for (const Framebuffer& s : shifted) ok = ok && s.id[i] == ref.id[i];
      inside[i] = ok;
    }
  auto fit = [&](const Framebuffer& fb, const std::function<float(float)>& f = {}, bool mirror_x = false,
                 bool mirror_y = false) {
    double s2 = 0;
    size_t n = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const size_t src = at(mirror_x ? w - 1 - x : x, mirror_y ? h - 1 - y : y), dst = at(x, y);
        if (!inside[dst]) continue;
        ++n;
        for (int k = 0; k < 3; ++k) {
          float v = enc.prep(fb.rgba[4 * src + size_t(k)]);
          if (f) v = enc.prep(f(v));
          const double d = double(v) - theirs[3 * dst + size_t(k)];
          s2 += d * d;
        }
      }
    return n > 0 ? std::sqrt(s2 / (3.0 * double(n))) : 0.0;
  };
  c.fit_as_given = fit(ref);
  auto add = [&](std::string name, double rmse) { c.hypotheses.push_back({std::move(name), rmse}); };
  for (float f : {0.5f, 0.67f, 1.5f, 2.0f}) {
    Scene copy = scene;
    for (Mesh& m : copy.meshes)
      for (Material& mat : m.materials) mat.ns *= f;
    for (Sphere& s : copy.spheres) s.material.ns *= f;
    add(fmt::format("specular exponent ns x {:g}", f), fit(render_copy(copy, settings)));
  }
  if (std::any_of(scene.lights.begin(), scene.lights.end(), [](const Light& l) { return l.a1 != l.a2; })) {
    Scene copy = scene;
    for (Light& l : copy.lights) std::swap(l.a1, l.a2);
    add("attenuation coefficients a1 and a2 swapped", fit(render_copy(copy, settings)));
  }
  auto with = [&](std::string name, const std::function<void(RenderSettings&)>& change) {
    RenderSettings s = settings;
    change(s);
    add(std::move(name), fit(render(scene, accel, s)));
  };
  if (settings.shading != ShadingMode::none) {
    const bool phong_spec = settings.specular_model == SpecularModel::phong;
    with(phong_spec ? "Blinn's specular (half vector) instead of Phong's" : "Phong's specular (reflection) instead of Blinn's",
         [&](RenderSettings& s) { s.specular_model = phong_spec ? SpecularModel::blinn : SpecularModel::phong; });
  }
  if (settings.shading == ShadingMode::phong)
    with("per-vertex (Gouraud) lighting instead of per-pixel (Phong)",
         [](RenderSettings& s) { s.shading = ShadingMode::gouraud; });
  if (settings.shading == ShadingMode::gouraud)
    with("per-pixel (Phong) lighting instead of per-vertex (Gouraud)",
         [](RenderSettings& s) { s.shading = ShadingMode::phong; });
  if (settings.shading == ShadingMode::gouraud || settings.shading == ShadingMode::phong) {
    const bool persp = settings.interpolation == Interpolation::perspective;
    with(persp ? "screen-space interpolation instead of perspective-correct"
               : "perspective-correct interpolation instead of screen-space",
         [&](RenderSettings& s) { s.interpolation = persp ? Interpolation::screen : Interpolation::perspective; });
  }
  with("half-pixel camera shift (samples at pixel corners, -0.5, -0.5)", [](RenderSettings& s) {
    s.sample_offset_x = -0.5f;
    s.sample_offset_y = -0.5f;
  });
  with("half-pixel camera shift (+0.5, +0.5)", [](RenderSettings& s) {
    s.sample_offset_x = 0.5f;
    s.sample_offset_y = 0.5f;
  });
  add("sRGB applied twice (or sRGB values stored as linear)", fit(ref, [](float v) { return srgb_encode(v); }));
  add("sRGB encoding missing (linear values stored as sRGB codes)", fit(ref, [](float v) { return srgb_decode(v); }));
  add("mirrored image (left and right swapped)", fit(ref, {}, true, false));
  add("flipped image (rows bottom-up)", fit(ref, {}, false, true));
  std::stable_sort(c.hypotheses.begin(), c.hypotheses.end(),
                   [](const Hypothesis& a, const Hypothesis& b) { return a.rmse < b.rmse; });
  if (!c.hypotheses.empty() && c.hypotheses[0].rmse < t.explanation_ratio * c.fit_as_given)
    c.explanation = c.hypotheses[0];
  return c;
}

std::string format_image_check(const ImageCheck& c) {
  const Tolerances& t = c.tolerances;
  std::string s = fmt::format("{} against {} ({} x {}, {}): {} {}-bit{}{}\n", c.image, c.scene, c.width, c.height,
                              c.mode, c.file.format, c.file.bits, c.file.is_float ? " float (linear)" : " sRGB-encoded",
                              c.file.has_alpha ? ", alpha = coverage" : ", coverage from the background colour");
  if (c.file.jpeg)
    s += "  JPEG: lossy; each pixel may be off by 6 more codes and 1% of the judged pixels beyond that "
         "(a JPEG cannot show a 1e-4 agreement)\n";
  s += fmt::format("  judged {} px: rmse {:.3g}, max {:.3g}, p99.9 {:.3g}, > 1e-3 {:.3g}%, > 1/255 {:.3g}%, over "
                   "the bound {} px ({:.3g}%)\n",
                   c.judged, c.rmse, c.max_abs, c.p999, 100 * c.share_over_1e3, 100 * c.share_over_255,
                   c.over_bound, 100 * c.share_over_bound);
  s += fmt::format("  by class: interior edge {}, highlight {}, spot edge {}; apart: tie-breaks {}, silhouette {}, "
                   "spheres {}\n",
                   c.interior_edge, c.highlight, c.spot_edge, c.tie_breaks, c.silhouette, c.sphere_pixels);
  s += fmt::format("  coverage: reference only {} at edge / {} isolated, image only {} / {} ({:.3g}% of covered)\n",
                   c.only_reference_at_edge, c.only_reference_isolated, c.only_image_at_edge, c.only_image_isolated,
                   100 * c.coverage_disagreement());
  if (c.nonfinite_pixels > 0)
    s += fmt::format("  {} pixel(s) of the image hold NaN or infinity: an error of infinite size, never held\n",
                     c.nonfinite_pixels);
  if (c.judged == 0)
    s += "  no pixel judged: nothing is covered inside a mesh by both (exact spheres are not judged: a rasterizer "
         "draws triangles)\n";
  if (!c.worst.empty()) {
    s += "  worst pixels (x, y: error, over the bound by, class, reference -> image):\n";
    for (const PixelNote& p : c.worst)
      s += fmt::format("    {:4}, {:4}: {:.3g}, {:+.3g}, {}, ({:.4g} {:.4g} {:.4g}) -> ({:.4g} {:.4g} {:.4g})\n", p.x,
                       p.y, p.error, p.excess, p.kind, p.reference.r, p.reference.g, p.reference.b, p.image.r,
                       p.image.g, p.image.b);
  }
  if (c.fit_as_given >= 0) {
    s += fmt::format("  diagnosis: rmse inside the meshes {:.3g} for the scene as given; under each hypothesis:\n",
                     c.fit_as_given);
    for (const Hypothesis& h : c.hypotheses)
      s += fmt::format("    {:.3g} ({:.3g}x)  {}\n", h.rmse, c.fit_as_given > 0 ? h.rmse / c.fit_as_given : 0.0,
                       h.name);
    s += c.explanation ? fmt::format("  most likely: {} (rmse {:.3g}x the scene as given)\n", c.explanation->name,
                                     c.explanation->rmse / c.fit_as_given)
                       : fmt::format("  no hypothesis explains it (none under {:g}x the scene as given)\n",
                                     t.explanation_ratio);
  }
  s += fmt::format("bound: every judged pixel within {:g}{}{}, and at most {:g}% coverage disagreement: {}\n",
                   t.max_error,
                   t.code_bits ? fmt::format(" + {:g} code(s) of {}-bit sRGB", t.quantisation_codes, t.code_bits) : "",
                   t.allowed_fraction > 0 ? fmt::format(" (but {:g}%)", 100 * t.allowed_fraction) : "",
                   100 * t.coverage_disagreement, c.held ? "held" : "EXCEEDED");
  return s;
}

std::string image_check_json(const ImageCheck& c) {
  using nlohmann::ordered_json;
  const Tolerances& t = c.tolerances;
  auto rgb = [](Rgb v) { return ordered_json::array({v.r, v.g, v.b}); };
  auto pixels = [&](const std::vector<PixelNote>& v) {
    ordered_json a = ordered_json::array();
    for (const PixelNote& p : v)
      a.push_back({{"x", p.x}, {"y", p.y}, {"error", p.error}, {"excess", p.excess}, {"class", p.kind},
                   {"reference", rgb(p.reference)}, {"image", rgb(p.image)}});
    return a;
  };
  ordered_json j;
  j["scene"] = c.scene;
  j["image"] = c.image;
  j["mode"] = c.mode;
  j["width"] = c.width;
  j["height"] = c.height;
  j["nonfinite_pixels"] = c.nonfinite_pixels;  // then max_abs and rmse are infinite (JSON: null)
  j["file"] = {{"format", c.file.format}, {"channels", c.file.channels}, {"bits", c.file.bits},
               {"float", c.file.is_float}, {"srgb_decoded", c.file.srgb_decoded}, {"alpha", c.file.has_alpha},
               {"jpeg", c.file.jpeg}};
  j["tolerances"] = {{"max_error", t.max_error},
                     {"code_bits", t.code_bits},
                     {"quantisation_codes", t.quantisation_codes},
                     {"half_ulp", t.half_ulp},
                     {"allowed_fraction_over", t.allowed_fraction},
                     {"reference_clamped", t.reference_clamped},
                     {"coverage_from", t.coverage},
                     {"max_coverage_disagreement", t.coverage_disagreement},
                     {"tie_break_shift_px", {t.tie_break_shift, t.tie_break_snap}},
                     {"explanation_ratio", t.explanation_ratio}};
  j["judged"] = c.judged;
  j["rmse"] = c.rmse;
  j["max_abs"] = c.max_abs;
  j["p999"] = c.p999;
  j["share_over_1e-3"] = c.share_over_1e3;
  j["share_over_1_255"] = c.share_over_255;
  j["over_bound"] = c.over_bound;
  j["share_over_bound"] = c.share_over_bound;
  j["worst_excess"] = c.worst_excess;
  j["classes"] = {{"interior_edge", c.interior_edge}, {"highlight", c.highlight}, {"spot_edge", c.spot_edge}};
  j["apart"] = {{"tie_breaks", c.tie_breaks}, {"silhouette", c.silhouette}, {"spheres", c.sphere_pixels}};
  j["coverage"] = {{"reference_only_at_edge", c.only_reference_at_edge},
                   {"reference_only_isolated", c.only_reference_isolated},
                   {"image_only_at_edge", c.only_image_at_edge},
                   {"image_only_isolated", c.only_image_isolated},
                   {"disagreement", c.coverage_disagreement()},
                   {"first", pixels(c.coverage)}};
  j["worst"] = pixels(c.worst);
  if (c.fit_as_given >= 0) {
    ordered_json hs = ordered_json::array();
    for (const Hypothesis& h : c.hypotheses) hs.push_back({{"name", h.name}, {"rmse", h.rmse}});
    j["diagnosis"] = {{"rmse_as_given", c.fit_as_given},
                      {"hypotheses", hs},
                      {"explanation", c.explanation ? ordered_json(c.explanation->name) : ordered_json(nullptr)}};
  }
  j["verdict"] = c.held ? "held" : "exceeded";
  return j.dump(2) + "\n";
}

}  // namespace shadecast
