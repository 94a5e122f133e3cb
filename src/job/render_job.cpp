// SPDX-License-Identifier: Apache-2.0
#include "job/render_job.h"

#include <cstdint>

#include <fmt/format.h>

#include "base/huge_pages.h"
#include "job/frame_memory.h"
#include "scene/texture_sampler.h"
#include "job/job_inputs.h"
#include "job/scene_source.h"
#include "scene/scene_info.h"
#include "scene/scene_loader.h"
#include "shade/features.h"
#include "shadecast/base/error.h"

namespace shadecast {
namespace {

// The frames of the camera sequence this job renders: --frame N, --frames A:B:S or all
// of them (one frame, 0, without a sequence).
std::vector<int> frames_to_render(const RenderRequest& r, size_t camera_count) {
  if (r.cameras.empty()) return {0};
  const int last_camera = int(camera_count) - 1;
  if (r.frame && *r.frame > last_camera)
    throw InputError(fmt::format("--frame {}: {} holds {} cameras (frames 0 to {})", *r.frame, r.cameras,
                                 camera_count, last_camera));
  if (r.frames && r.frames->last > last_camera)
    throw InputError(fmt::format("--frames {}:{}: {} holds {} cameras (frames 0 to {})", r.frames->first,
                                 r.frames->last, r.cameras, camera_count, last_camera));
  const FrameSpan s = r.frame ? FrameSpan{*r.frame, *r.frame, 1} : r.frames.value_or(FrameSpan{0, last_camera, 1});
  std::vector<int> frames;
  // In 64 bits: `1:3:2147483647` stepped past INT_MAX and wrapped around.
  for (int64_t f = s.first; f <= s.last; f += s.step) frames.push_back(int(f));
  return frames;
}

// The frames of one job, planned before any is rendered: each one's settings (the
// overrides on the scene's, its camera, its tile) and files.
std::vector<FrameJob> plan_frames(const RenderRequest& r, const RenderSettings& settings,
                                  const std::vector<CameraDesc>& cameras, const std::vector<int>& frames) {
  std::vector<FrameJob> jobs;
  for (const int f : frames) {
    FrameJob job;
    job.frame = f;
    job.settings = settings;
    if (!cameras.empty()) job.settings.camera = r.overrides.applied_to(cameras[size_t(f)]);
    const CameraDesc& camera = job.settings.camera;
    const std::string where = cameras.empty() ? "" : fmt::format(" (frame {} of {})", f, r.cameras);
    if (r.tile && r.tile->second > camera.height)
      throw InputError(fmt::format("--tile {}/{}: needs n <= the image height ({}){}", r.tile->first, r.tile->second,
                                   camera.height, where));
    if (r.tile) job.settings.crop = tile_of(camera.width, camera.height, r.tile->first, r.tile->second);
    job.output = cameras.empty() ? r.output : frame_path(r.output, f);
    job.preview = cameras.empty() || r.preview.empty() ? r.preview : frame_path(r.preview, f);
    job.where = r.scene + where;
    jobs.push_back(std::move(job));
  }
  return jobs;
}

// Every file the job writes (each frame's image and preview, the stats), for the one
// check against the inputs and each other.
std::vector<OutputPath> job_outputs(const RenderRequest& r, const std::vector<FrameJob>& frames) {
  std::vector<OutputPath> out;
  for (const FrameJob& f : frames) {
    out.push_back({f.output, "-o"});
    if (!f.preview.empty()) out.push_back({f.preview, "--preview"});
  }
  if (!r.stats_json.empty() && r.stats_json != stdin_path) out.push_back({r.stats_json, "--stats-json"});
  return out;
}

}  // namespace

// How the scene is prepared, as far as it changes pixels: the normals rule (a crease
// angle in its shortest exact form, not to_string's rounded one) and what a missing map
// does (the maps' hashes say which were missing).
std::string preparation_text(const SceneDesc& d, const std::vector<SceneOverride>& sets) {
  const std::string normals = d.normals.kind == NormalsRule::Kind::crease ? fmt::format("{}", d.normals.crease_deg)
                                                                          : to_string(d.normals);
  std::string text = fmt::format("normals={} missing_textures={}", normals, name_of(d.missing_textures));
  // The --set overrides change the scene the file's hash names: each recorded, in order.
  for (const SceneOverride& o : sets) text += " set:" + describe_overrides({o});
  return text;
}

std::string frame_path(const std::string& pattern, int frame) {
  const size_t a = pattern.find('#'), b = pattern.find_first_not_of('#', a);
  const size_t width = (b == std::string::npos ? pattern.size() : b) - a;
  return pattern.substr(0, a) + fmt::format("{:0{}}", frame, width) + (b == std::string::npos ? "" : pattern.substr(b));
}

RenderJob load_render_job(const RenderRequest& r) {
  std::string scene_text;
  SceneArgument argument = load_scene_argument(r.scene, r.scene_sets, r.missing_textures, &scene_text);
  SceneDesc& desc = argument.desc;
  std::vector<CameraDesc> cameras;
  if (!r.cameras.empty()) {
    cameras = load_cameras(r.cameras);
    desc.settings.camera = cameras[0];
  }
  const std::vector<int> frames = frames_to_render(r, cameras.size());
  if (r.normals) desc.normals = *r.normals;
  const std::string preparation = preparation_text(desc, r.scene_sets);
  // Prepared with what the frames' settings read (a sequence's frames differ only in
  // their camera).
  const RenderSettings settings = r.overrides.applied_to(desc.settings);
  RenderJob job;
  // The load's released arrays are kept for the first frame's framebuffer instead of
  // fresh pages (base/huge_pages.h; the command line gives the rest back after it).
  set_recycled_pages_budget(framebuffer_bytes(settings, desc.lights.size()));
  job.scene = prepare_scene_argument(std::move(argument), needs(settings).vertex_normals);
  if (r.warn)
    for (const std::string& w : loader_warnings(job.scene)) r.warn(w);
  job.frames = plan_frames(r, r.overrides.applied_to(job.scene.settings), cameras, frames);
  job.preparation = preparation;
  job.sequence = !cameras.empty();
  job.tile = r.tile;
  // Now that every input is known (the meshes and their MTL files), every frame's files,
  // before any work.
  check_job_outputs(job_outputs(r, job.frames), job.scene, {r.cameras});
  job.hashes = hash_inputs_later(input_files(job.scene, r.cameras, r.scene == stdin_path ? &scene_text : nullptr),
                                 settings.threads);
  for (const FrameJob& f : job.frames)
    check_frame_memory(f.settings, job.scene.lights.size(), !f.preview.empty(), f.where,
                       job.scene.texture_sampler ? job.scene.texture_sampler->memory_bytes() : 0);
  return job;
}

ImageMetadata RenderJob::provenance(const FrameJob& f, bool fast_bvh) const {
  return provenance_metadata({SHADECAST_VERSION, hashes.get(), f.settings, preparation, tile,
                              sequence ? std::optional<int>(f.frame) : std::nullopt, fast_bvh ? "fast" : "quality"});
}

}  // namespace shadecast
