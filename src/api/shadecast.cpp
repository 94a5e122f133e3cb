// SPDX-License-Identifier: Apache-2.0
// The library's face (shadecast.h) over the pipeline: the same calls, in the same
// order, as `shadecast render` and `shadecast validate --image` make, so a library
// render is the command line's render bit for bit. EXR and PNG are written (and EXR
// read) by the core; only a JPEG, or judging a PNG, JPEG or TIFF, loads the image
// plugin, on the first call that needs it, so that a program (or `import shadecast`)
// that renders to EXR never loads OpenImageIO's ~260 libraries.
#include "shadecast/shadecast.h"

#include <cmath>
#include <new>
#include <optional>
#include <mutex>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/atomic_file.h"
#include "shadecast/base/error.h"
#include "io/frame_image.h"
#include "io/image_files.h"
#include "io/image_plugin.h"
#include "io/provenance.h"
#include "job/frame_memory.h"
#include "job/scene_source.h"
#include "job/job_inputs.h"
#include "job/no_opengl.h"
#include "job/render_job.h"
#include "options/render_options.h"
#include "scene/scene.h"
#include "shade/features.h"
#include "scene/scene_info.h"
#include "scene/scene_json.h"
#include "scene/normals_rule.h"
#include "scene/scene_loader.h"
#include "scene/scene_overrides.h"
#include "scene/texture_sampler.h"
#include "trace/accel.h"
#include "trace/render.h"
#include "validate/image_check.h"
#ifdef SHADECAST_HAVE_GL
#include "validate/gl/validate.h"
#endif

namespace shadecast::api {

// The prepared geometry and its BVH, built on the first render, once: renders in
// several threads share it, and so does every scene made from it with another camera or
// other lights (Scene::with_camera, with_lights).
struct Geometry {
  std::shared_ptr<const shadecast::Scene> scene;  // the one the BVH was built over
  std::once_flag accel_once;
  std::unique_ptr<Accel> accel;

  const Accel& bvh() {
    // Embree's fast build, as the command line's single frame (render --bvh auto).
    std::call_once(accel_once, [&] { accel = std::make_unique<Accel>(*scene, BuildQuality::fast); });
    return *accel;
  }
};

struct Scene::Impl {
  std::shared_ptr<Geometry> geometry;
  std::shared_ptr<const shadecast::Scene> prepared;  // the geometry's, or a copy of it with other lights
  RenderSettings settings;                           // the prepared scene's, or with another camera
  std::vector<LightDesc> lights;                     // as the scene gave them (lights_json)
  // What an image of it records of how it was made, as `shadecast render` records it
  // (io/provenance.h): the inputs' hashes and how the scene was read (its --set keys).
  InputHashes hashes;
  std::string preparation;

  // `sets` were applied to the scene's text; `text`: the scene's, where it is no file.
  Impl(SceneArgument a, const std::vector<SceneOverride>& sets, const std::string* text)
      : settings(a.desc.settings), lights(a.desc.lights), preparation(preparation_text(a.desc, sets)) {
    prepared = std::make_shared<const shadecast::Scene>(prepare_scene_argument(std::move(a)));
    geometry = std::make_shared<Geometry>();
    geometry->scene = prepared;
    hashes = hash_inputs(*prepared, "", text);
  }
  Impl(const Impl&) = default;
  const shadecast::Scene& scene() const { return *prepared; }
  const Accel& bvh() const { return geometry->bvh(); }
};

namespace {

// Found beside libshadecast.so, as the texture plugin is (base/plugin_loader.h).
ImagePlugin& images() {
  static ImagePlugin plugin;
  return plugin;
}

}  // namespace

const char* version() { return SHADECAST_VERSION; }

Scene::Scene(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
const RenderSettings& Scene::settings() const { return impl_->settings; }
const std::string& Scene::path() const { return impl_->scene().path; }
std::vector<std::string> Scene::light_names() const { return impl_->scene().light_names(); }
std::string Scene::describe() const {
  const shadecast::Scene& s = impl_->scene();
  const FeatureSet features = derive_features(s, settings());
  return describe_scene(s) + describe_features(features, choose_kernel(features, settings().kernel));
}

std::string Scene::summary() const {
  const shadecast::Scene& s = impl_->scene();
  const SceneCounts c = count_scene(s);
  const RenderSettings& r = settings();
  return fmt::format("{}: {} object{} ({} mesh{}, {} sphere{}), {} triangles, {} light{}; {} shading, {} specular, "
                     "{} x {}, supersample {}",
                     s.path, c.objects, c.objects == 1 ? "" : "s", c.meshes, c.meshes == 1 ? "" : "es", c.spheres,
                     c.spheres == 1 ? "" : "s", c.triangles, c.lights, c.lights == 1 ? "" : "s", to_string(r.shading),
                     to_string(r.specular_model), r.camera.width, r.camera.height, r.supersample);
}

namespace {

std::vector<SceneOverride> overrides_of(const LoadOptions& o) {
  std::vector<SceneOverride> out;
  // Through --set's parser: the same checks of the key, and the same messages.
  for (const auto& [key, value] : o.sets) out.push_back(parse_override(key + "=" + value, "overrides"));
  return out;
}

MissingTextures missing_textures_of(const LoadOptions& o) {
  return o.missing_textures.empty() ? MissingTextures{} : parse_named<MissingTextures>(o.missing_textures, "--missing-textures");
}

// --normals over the scene's `normals` key, as the command line's render job sets it.
SceneArgument with_normals(SceneArgument a, const LoadOptions& o) {
  if (o.normals.empty()) return a;
  const std::optional<NormalsRule> rule = parse_normals_rule(o.normals);
  if (!rule) throw InputError(fmt::format("--normals {}: expected {}", o.normals, normals_rule_expected()));
  a.desc.normals = *rule;
  return a;
}

}  // namespace

std::string Scene::camera_json() const { return shadecast::camera_json(settings().camera); }

std::string Scene::lights_json() const { return shadecast::lights_json(impl_->lights); }

Scene Scene::with_camera(const std::string& camera_json) const {
  // Checked as a camera of a --cameras sequence is: the same keys and messages.
  const std::vector<CameraDesc> cameras = parse_cameras("[" + camera_json + "]", path() + ": camera");
  auto impl = std::make_shared<Impl>(*impl_);
  impl->settings.camera = cameras.at(0);
  return Scene(std::move(impl));
}

Scene Scene::with_lights(const std::string& lights_json) const {
  // Read as the lights of a scene file (its keys, checks and messages), around this
  // camera; the file format needs an object, which is read and never prepared.
  const SceneDesc desc = shadecast::parse_scene(
      fmt::format(R"({{"camera": {}, "objects": [{{"sphere": {{"center": [0, 0, 0], "radius": 1}}}}], "lights": {}}})",
                  camera_json(), lights_json),
      path());
  auto impl = std::make_shared<Impl>(*impl_);
  auto relit = std::make_shared<shadecast::Scene>(impl_->scene());
  place_lights(*relit, desc.lights);
  impl->prepared = std::move(relit);
  impl->lights = desc.lights;
  // Recorded as `--set lights=[...]` would be: the file's hash no longer says them.
  impl->preparation += " set:" + describe_overrides({{"lights", shadecast::lights_json(desc.lights)}});
  return Scene(std::move(impl));
}

// A scene file or a bare OBJ (its camera and lights by the rule), as the command line
// reads its argument; "-" stays a file of that name here (the library reads no standard input).
Scene load_scene(const std::string& path, const LoadOptions& options) {
  const std::vector<SceneOverride> sets = overrides_of(options);
  SceneArgument a = load_scene_argument(path == "-" ? "./-" : path, sets, missing_textures_of(options));
  return Scene(std::make_shared<Scene::Impl>(with_normals(std::move(a), options), sets, nullptr));
}
Scene parse_scene(const std::string& json, const std::string& path, const LoadOptions& options) {
  const std::vector<SceneOverride> sets = overrides_of(options);
  SceneArgument a;
  a.desc = shadecast::parse_scene(apply_overrides(json, path, sets), path);
  a.desc.missing_textures = missing_textures_of(options);
  return Scene(std::make_shared<Scene::Impl>(with_normals(std::move(a), options), sets, &json));
}

RenderSettings with_options(RenderSettings settings, const std::vector<std::pair<std::string, std::string>>& options) {
  SettingsOverrides o;
  o.threads = settings.threads;
  for (const auto& [name, value] : options) set_render_option(o, name, value);
  return o.applied_to(std::move(settings));
}

std::vector<std::string> option_names() { return render_option_names(); }

std::vector<OptionInfo> option_table() {
  std::vector<OptionInfo> out;
  for (const RenderOption& o : render_options()) out.push_back({o.name, o.help, o.value_form, o.default_text});
  // What `render` sets about reading the scene (LoadOptions), with the names of their tables.
  out.push_back({"normals", normals_option_help(), normals_rule_expected(), "the scene's", true});
  out.push_back({"missing-textures", missing_textures_help(), names_of<MissingTextures>("|", "|"),
                 name_of(MissingTextures{}), true});
  return out;
}

void check_exposure(double exposure) {
  if (!exposure_in_range(exposure))
    throw InputError(fmt::format("exposure {}: must be a number of stops in [-{}, {}]", exposure, max_exposure_stops,
                                 max_exposure_stops));
}

void to_srgb8(const float* linear, size_t count, uint8_t* codes, double exposure) {
  check_exposure(exposure);
  const Exposure exposed(exposure);
  for (size_t i = 0; i < count; ++i) codes[i] = srgb8(exposed(linear[i]));
}

void watch_signals() { remove_temporary_files_on_signals(); }

unsigned start_interruptible_work() { return shadecast::start_interruptible_work(); }

bool interrupt_unless_committed(const std::function<bool()>& check, unsigned since) {
  return shadecast::interrupt_unless_committed(check, since);
}

void check_outputs(const Scene& scene, const std::vector<std::pair<std::string, std::string>>& outputs) {
  std::vector<OutputPath> list;
  for (const auto& [path, name] : outputs) list.push_back({path, name.c_str()});
  check_job_outputs(list, scene.impl().scene());
}

Framebuffer render(const Scene& scene, const RenderSettings& settings, RenderStats* stats) {
  RenderReport report;
  // Between tiles: a signal seen since the render began (watch_signals) stops it, so
  // Ctrl-C in Python takes effect within a tile, not when a long render returns.
  const auto stop_on_signal = [before = signals_seen_count()](size_t, size_t) {
    if (signals_seen_count() != before || interrupted_by_front_end())
      throw std::runtime_error("render: interrupted by a signal");
  };
  // As the command line does before rendering: a frame that cannot fit is said with its
  // size (a 65536-wide frame was a bare std::bad_alloc, or the OOM killer).
  const size_t lights = scene.impl().scene().lights.size();
  const auto& maps = scene.impl().scene().texture_sampler;
  check_frame_memory(settings, lights, false, "render", maps ? maps->memory_bytes() : 0);
  std::optional<Framebuffer> frame;
  try {
    frame.emplace(shadecast::render(scene.impl().scene(), scene.impl().bvh(), settings, &report, stop_on_signal));
  } catch (const std::bad_alloc&) {
    const CameraDesc& c = settings.camera;
    throw InputError(fmt::format("render: out of memory for a {} x {} frame (about {:.2f} GiB with its AOVs); render it "
                                 "smaller or in parts (tile)",
                                 c.width, c.height, double(frame_memory_bytes(settings, lights, false)) / double(1ull << 30)));
  }
  Framebuffer& fb = *frame;
  if (stats) {
    stats->kernel = report.kernel.name();
    stats->features = describe_features(report.features, report.kernel);
    stats->features_json = feature_set_json(report.features);
    stats->isa = report.target.describe();
    stats->prepass_s = report.prepass_s;
    stats->trace_shade_s = report.trace_shade_s;
    stats->nonfinite_pixels = report.nonfinite_pixels;
  }
  return std::move(fb);
}

Image to_image(const Framebuffer& fb, const std::string& compression) {
  // No provenance: a bare framebuffer does not say which scene and settings made it
  // (docs/api.md); `shadecast render` records it.
  return frame_image(fb, {}, compression);
}

Image to_image(const Framebuffer& fb, const Scene& scene, const RenderSettings& settings, const std::string& compression) {
  // A single frame, as `shadecast render` records one (its BVH: the library's fast build).
  const Scene::Impl& s = scene.impl();
  return frame_image(fb, provenance_metadata({SHADECAST_VERSION, s.hashes, settings, s.preparation, {}, {}, "fast"}),
                     compression);
}

void write_image(const std::string& path, const Image& image, double exposure) {
  check_exposure(exposure);
  shadecast::write_image(path, image, images(), exposure);
}

void write_image(const std::string& path, const Framebuffer& fb, const std::string& compression) {
  write_image(path, to_image(fb, compression));
}

namespace {

Validation judged(const Scene& scene, const RenderSettings& settings, const ImageFile& image, const std::string& name,
                  double max_error) {
  ImageCheckOptions o;
  o.max_error = max_error;
  o.threads = settings.threads;
  const ImageCheck check = check_image(scene.impl().scene(), settings, image, name, o);
  return {check.held, format_image_check(check), image_check_json(check)};
}

}  // namespace

Validation validate_image(const Scene& scene, const RenderSettings& settings, const std::string& image_path,
                          double max_error) {
  return judged(scene, settings, read_image_file(image_path, images()), image_path, max_error);
}

Validation validate_image(const Scene& scene, const RenderSettings& settings, const Framebuffer& image,
                          double max_error) {
  if (image.width != image.full_width || image.height != image.full_height)
    throw InputError("validate_image: the framebuffer is a crop (a whole frame is judged)");
  return judged(scene, settings, image_file_of(image), "framebuffer", max_error);
}

Validation validate_raster(const Scene& scene, const RenderSettings& settings, const std::vector<std::string>& modes,
                           double max_error) {
#ifdef SHADECAST_HAVE_GL
  if (!std::isfinite(max_error) || !(max_error >= 0))  // NaN held anything, as check_image refuses
    throw InputError(fmt::format("max_error: must be a finite number >= 0 (got {})", max_error));
  const ValidateModes parsed = parse_validate_modes(modes);
  const RasterValidation v = validate_against_gl(scene.impl().scene(), settings,
                                                 {parsed.modes, parsed.fixed_function, settings.threads}, max_error);
  const std::string json = reports_json(scene.path(), v.rasterizer, max_error, v.reports, v.skipped);
  return {v.held, format_reports(v.reports) + (v.skipped.empty() ? "" : v.skipped + "\n"), json};
#else
  (void)scene, (void)settings, (void)modes, (void)max_error;
  throw std::runtime_error(no_opengl_message);
#endif
}

}  // namespace shadecast::api
