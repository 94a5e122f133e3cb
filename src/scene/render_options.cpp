#include "shadecast/scene/render_options.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "shadecast/base/error.h"

namespace shadecast {
namespace {

int int_option(const std::string& text, const char* option, int lo, int hi) {
  return int(parse_integer_option(text, option, lo, hi));
}

struct OptionSetter {
  const char* name;
  void (*set)(SettingsOverrides& o, const std::string& value);
};

// One line per option: its command-line name and what it sets.
const OptionSetter option_setters[] = {
    {"shading", [](SettingsOverrides& o, const std::string& v) { o.shading = parse_shading_option(v, "--shading"); }},
    {"specular",
     [](SettingsOverrides& o, const std::string& v) { o.specular_model = parse_specular_option(v); }},
    {"polygons", [](SettingsOverrides& o, const std::string& v) { o.polygons = parse_polygons_option(v); }},
    {"flat-point", [](SettingsOverrides& o, const std::string& v) { o.flat_point = parse_flat_point_option(v); }},
    {"width", [](SettingsOverrides& o, const std::string& v) { o.width = int_option(v, "--width", 1, max_image_side); }},
    {"height",
     [](SettingsOverrides& o, const std::string& v) { o.height = int_option(v, "--height", 1, max_image_side); }},
    {"supersample",
     [](SettingsOverrides& o, const std::string& v) {
       o.supersample = int_option(v, "--supersample", 1, max_supersample);
     }},
    {"threads",
     [](SettingsOverrides& o, const std::string& v) { o.threads = int_option(v, "--threads", 0, max_threads); }},
    {"aov", [](SettingsOverrides& o, const std::string& v) { o.aovs = parse_aov_option(v); }},
    {"kernel",
     [](SettingsOverrides& o, const std::string& v) {
       if (v != "auto" && v != "generic")
         throw InputError(fmt::format("--kernel: {} not in {{auto,generic}}", v));
       o.kernel = v == "generic" ? KernelRequest::generic : KernelRequest::automatic;
     }},
};

}  // namespace

long long parse_integer_option(const std::string& text, const std::string& option, long long lo, long long hi) {
  long long v = 0;
  const char* const end = text.data() + text.size();
  const auto [at, ec] = std::from_chars(text.data(), end, v);
  if (ec == std::errc::result_out_of_range || (ec == std::errc() && at == end && (v < lo || v > hi)))
    throw InputError(fmt::format("{} {}: must be an integer in [{}, {}]", option, text, lo, hi));
  if (ec != std::errc() || at != end || text.empty())
    throw InputError(fmt::format("{} {}: not an integer (decimal digits expected)", option, text));
  return v;
}

std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

namespace {
// The setting `name` names, through one of render_settings.h's parse_* functions, or an
// error naming the option and what it accepts.
template <class Parse>
auto named_setting(const std::string& name, Parse parse, const char* option, const char* noun, const char* expected) {
  if (auto m = parse(name)) return *m;
  throw InputError(fmt::format("{}: unknown {} \"{}\" (expected {})", option, noun, name, expected));
}
}  // namespace

ShadingMode parse_shading_option(const std::string& name, const char* option) {
  return named_setting(name, parse_shading_mode, option, "mode", "none, flat, gouraud or phong");
}
SpecularModel parse_specular_option(const std::string& name) {
  return named_setting(name, parse_specular_model, "--specular", "model", "phong or blinn");
}
PolygonMode parse_polygons_option(const std::string& name) {
  return named_setting(name, parse_polygon_mode, "--polygons", "mode", "lecture or triangles");
}
FlatPoint parse_flat_point_option(const std::string& name) {
  return named_setting(name, parse_flat_point, "--flat-point", "point", "centroid or first_vertex");
}

std::vector<ShadingMode> parse_shading_list(const std::string& list, const char* option) {
  std::vector<ShadingMode> out;
  for (const std::string& item : split_list(list)) out.push_back(parse_shading_option(item, option));
  if (out.empty()) throw InputError(fmt::format("{}: names no mode", option));
  return out;
}

AovSet parse_aov_option(const std::string& list) {
  AovSet a;
  for (const std::string& item : split_list(list)) {
    if (item == "z") a.z = true;
    else if (item == "n") a.n = true;
    else if (item == "p") a.p = true;
    else if (item == "id") a.id = true;
    else if (item == "face") a.face = true;
    else if (item == "uv") a.uv = true;
    else if (item == "ambient") a.ambient = true;
    else if (item == "diffuse") a.diffuse = true;
    else if (item == "specular") a.specular = true;
    else if (item == "terms") a.ambient = a.diffuse = a.specular = true;
    else if (item == "lights") a.lights = true;
    else
      throw InputError(fmt::format(
          "--aov: unknown channel \"{}\" (expected z, n, p, id, face, uv, ambient, diffuse, specular, terms, lights)", item));
  }
  return a;
}

ValidateModes parse_validate_modes(const std::string& list) {
  ValidateModes v;
  if (list.empty() || list == "all") {
    v.modes = {ShadingMode::none, ShadingMode::flat, ShadingMode::gouraud, ShadingMode::phong};
    return v;
  }
  v.fixed_function = false;
  for (const std::string& item : split_list(list)) {
    if (item == "fixed") v.fixed_function = true;
    else if (auto m = parse_shading_mode(item)) v.modes.push_back(*m);
    else
      throw InputError(fmt::format("--mode: unknown mode \"{}\" (expected none, flat, gouraud, phong, fixed or all)", item));
  }
  if (v.modes.empty() && !v.fixed_function) throw InputError("--mode: names no mode");
  return v;
}

void set_render_option(SettingsOverrides& o, const std::string& name, const std::string& value) {
  for (const OptionSetter& s : option_setters)
    if (name == s.name) return s.set(o, value);
  throw InputError(fmt::format("--{}: unknown render option (expected one of {})", name,
                               fmt::join(render_option_names(), ", ")));
}

std::vector<std::string> render_option_names() {
  std::vector<std::string> out;
  for (const OptionSetter& s : option_setters) out.push_back(s.name);
  return out;
}

CameraDesc SettingsOverrides::applied_to(CameraDesc c) const {
  const CameraDesc scene = c;
  const double aspect = double(c.width) / c.height;
  // A side derived from the aspect ratio has the same bound as one given (in double,
  // so a tall camera's derived height cannot wrap around int).
  auto derived = [&](double side, const char* option, int given, const char* which) {
    const double v = std::max(1.0, std::round(side));
    if (v > max_image_side)
      throw InputError(fmt::format("{} {}: the camera's aspect ratio ({} x {}) makes the {} {:.0f}, over {}", option,
                                   given, scene.width, scene.height, which, v, max_image_side));
    return int(v);
  };
  if (width) c.width = *width;
  if (height) c.height = *height;
  if (width && !height) c.height = derived(*width / aspect, "--width", *width, "height");
  if (height && !width) c.width = derived(*height * aspect, "--height", *height, "width");
  return c;
}

RenderSettings SettingsOverrides::applied_to(RenderSettings s) const {
  if (shading) s.shading = *shading;
  if (specular_model) s.specular_model = *specular_model;
  if (polygons) s.polygons = *polygons;
  if (flat_point) s.flat_point = *flat_point;
  if (supersample) s.supersample = *supersample;
  if (aovs) s.aovs = *aovs;
  if (kernel) s.kernel = *kernel;
  s.camera = applied_to(s.camera);
  s.threads = threads;
  return s;
}

}  // namespace shadecast
