// SPDX-License-Identifier: Apache-2.0
// `shadecast validate`: the ray caster against OpenGL (validate/gl/), or, with --image,
// against another renderer's image (validate/image_check.h).
#include <fmt/format.h>

#include "base/input_file.h"
#include "cli/command_output.h"
#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/option_checks.h"
#include "io/image_files.h"
#include "job/frame_output.h"
#include "job/job_inputs.h"
#include "job/no_opengl.h"
#include "job/scene_source.h"
#include "scene/polygons.h"
#include "validate/image_check.h"
#ifdef SHADECAST_HAVE_GL
#include "validate/gl/validate.h"
#endif

namespace shadecast::cli {
namespace {

// Validation compares with a rasterizer, which draws each triangle on its own: say so
// where that differs from the lecture's polygons the scene renders with.
void say_polygons_as_triangles(const Scene& scene, std::FILE* out) {
  if (const size_t n = polygon_count(scene.meshes); n > 0 && scene.settings.polygons == PolygonMode::lecture)
    fmt::print(out, "note: {} face{} of more than 3 corners compared as triangles (polygons: triangles), as a "
               "rasterizer draws them\n",
               n, n == 1 ? "" : "s");
}

// --json FILE (not "-": stdout is no file to check).
void add_json_output(const ValidateCommand& c, std::vector<OutputPath>& out) {
  if (!c.json.empty() && c.json != stdin_path) out.push_back({c.json, "--json"});
}

// validate --image: another renderer's image against the ray caster; no OpenGL needed.
int run_validate_image(const ValidateCommand& c, ImagePlugin& images) {
  const Scene scene = prepare_scene_argument(load_scene_argument(c.scene, scene_overrides(c.sets), c.missing_textures));
  std::vector<OutputPath> outputs;
  if (!c.diff.empty()) outputs.push_back({c.diff, "--diff"});
  add_json_output(c, outputs);
  check_job_outputs(outputs, scene, {c.image});
  check_input_file(c.image, "image", max_image_file_bytes);
  std::FILE* text = c.json == stdin_path ? stderr : stdout;  // stdout is the JSON's then
  say_polygons_as_triangles(scene, text);
  RenderSettings settings = scene.settings;
  if (c.mode) settings.shading = *c.mode;
  const ImageFile image = read_image_file(c.image, images);
  ImageCheckOptions o;
  o.max_error = c.max_error;
  o.threads = c.threads;
  const ImageCheck check = check_image(scene, settings, image, c.image, o);
  fmt::print(text, "{}", format_image_check(check));
  if (!c.diff.empty()) {
    make_parent(c.diff);
    images.get().write_heat_map(c.diff, check.width, check.height, check.error);
  }
  if (!c.json.empty()) write_machine_output(c.json, image_check_json(check));
  return check.held ? exit_ok : exit_bound_exceeded;
}

#ifdef SHADECAST_HAVE_GL
// validate's heat map of one mode: --diff itself when one mode is compared, else with
// the mode's first word before the extension (heat-phong.png, heat-fixed-function.png).
std::string diff_path(const std::string& diff, const std::string& label, size_t reports) {
  if (reports <= 1) return diff;
  const auto dot = diff.rfind('.');
  return diff.substr(0, dot) + "-" + label.substr(0, label.find(' ')) + diff.substr(dot);
}

// Every file validate may write: --diff itself (one mode compared, or all but one
// skipped), each mode's heat map (the fixed-function pipeline may be skipped), --json.
std::vector<OutputPath> validate_outputs(const ValidateCommand& c) {
  std::vector<std::string> labels;
  for (const ShadingMode m : c.modes) labels.push_back(to_string(m));
  if (c.fixed_function) labels.push_back("fixed-function");
  std::vector<OutputPath> out;
  if (!c.diff.empty()) {
    out.push_back({c.diff, "--diff"});
    if (labels.size() > 1)
      for (const std::string& label : labels) out.push_back({diff_path(c.diff, label, labels.size()), "--diff"});
  }
  add_json_output(c, out);
  return out;
}
#endif

}  // namespace

int run_validate(const ValidateCommand& c, ImagePlugin& images) {
  if (!c.image.empty()) return run_validate_image(c, images);
#ifdef SHADECAST_HAVE_GL
  const Scene scene = prepare_scene_argument(load_scene_argument(c.scene, scene_overrides(c.sets), c.missing_textures));
  check_job_outputs(validate_outputs(c), scene);
  require_triangles(scene);  // before the plugin is waited for
  std::FILE* text = c.json == stdin_path ? stderr : stdout;  // stdout is the JSON's then
  const ImageFunctions* plugin = c.diff.empty() ? nullptr : &images.get();
  const RasterValidation v =
      validate_against_gl(scene, scene.settings, {c.modes, c.fixed_function, c.threads}, c.max_error);
  fmt::print(text, "{}: {} x {}, {} triangles; rasterizer: {}\n", scene.path, scene.settings.camera.width,
             scene.settings.camera.height, scene.triangle_count(), v.rasterizer);
  fmt::print(text, "{}", format_reports(v.reports));
  say_polygons_as_triangles(scene, text);
  if (!v.skipped.empty()) fmt::print(text, "{}\n", v.skipped);
  if (plugin) {
    make_parent(c.diff);
    for (const ModeReport& r : v.reports)
      plugin->write_heat_map(diff_path(c.diff, r.label, v.reports.size()), r.width, r.height, r.error);
  }
  fmt::print(text, "{}{}", format_explanations(v.reports, c.max_error), format_bound(c.max_error, v.held));
  if (!c.json.empty())
    write_machine_output(c.json, reports_json(scene.path, v.rasterizer, c.max_error, v.reports, v.skipped));
  return v.held ? exit_ok : exit_bound_exceeded;
#else
  (void)c, (void)images;
  throw std::runtime_error(no_opengl_message);
#endif
}

}  // namespace shadecast::cli
