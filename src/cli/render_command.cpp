// SPDX-License-Identifier: Apache-2.0
// `shadecast render`: the arguments made into a render job (job/render_job.h), then its
// phases: skip what exists (--skip-existing), build the BVH once, render and write each
// frame, print what --stats and --stats-json ask for.
#include <chrono>

#include <fmt/format.h>

#include "base/huge_pages.h"
#include "base/memory_stats.h"
#include "cli/command_output.h"
#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/option_checks.h"
#include "cli/machine_output.h"
#include "cli/progress.h"
#include "cli/unused_options.h"
#include "io/image_files.h"
#include "job/frame_output.h"
#include "job/skip_existing.h"
#include "trace/accel.h"
#include "trace/render.h"

namespace shadecast::cli {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
double peak_mb() { return double(peak_resident_bytes()) / 1e6; }

// The command's render job: its arguments as they are, the frame range as the job's.
RenderRequest request_of(const RenderCommand& c) {
  const std::optional<FrameSpan> frames =
      c.frames ? std::optional<FrameSpan>({c.frames->first, c.frames->last, c.frames->step}) : std::nullopt;
  return {.scene = c.scene, .scene_sets = scene_overrides(c.sets), .cameras = c.cameras, .frame = c.frame, .frames = frames, .overrides = c.overrides,
          .tile = c.tile, .normals = c.normals, .missing_textures = c.missing_textures, .output = c.output,
          .preview = c.preview, .stats_json = c.stats_json, .warn = c.quiet ? nullptr : print_warning};
}

// A frame's pixels that the last guard zeroed are always said, --quiet or not: they are
// a wrong image, not noise (numerics.h, stored_value).
void report_nonfinite(const RenderReport& r, const std::string& output) {
  if (r.nonfinite_pixels > 0)
    fmt::print(stderr,
               "shadecast: warning: {}: {} pixel(s) computed as NaN or infinity (an input overflows float, or a bug) "
               "were written as 0\n",
               output, r.nonfinite_pixels);
}

// --skip-existing: true when the frame is there as it would be made now; one made
// otherwise is made again (and said so).
bool already_made(const RenderJob& job, const FrameJob& f, bool quiet) {
  const ExistingFrame e = existing_frame(job, f, job.provenance(f, false));
  if (!e.exists) return false;
  if (!quiet) {
    if (e.differs.empty()) fmt::print(stderr, "skipped {}: it exists and records the same provenance\n", f.output);
    else fmt::print(stderr, "rendering {} again: {}\n", f.output, e.differs);
  }
  return e.differs.empty();
}

// The times and peaks of the stages every frame shares.
struct SharedStages {
  double load_s = 0, load_peak_mb = 0, bvh_s = 0, bvh_peak_mb = 0;
  bool fast_bvh = false;
};

// One frame's own stages, after it was rendered and written.
struct FrameStages {
  double render_peak_mb = 0, write_s = 0, write_peak_mb = 0;
};

// `render --stats`: the feature set, the kernel and each stage of one frame.
void print_stats(const FrameJob& f, size_t pixels, const SharedStages& shared, const RenderReport& report,
                 const FrameStages& own, const ImagePlugin& images) {
  const RenderSettings& s = f.settings;
  const double rays = double(pixels) * s.supersample * s.supersample;
  fmt::print(stderr, "{}", describe_features(report.features, report.kernel));
  // Peak memory is the process's high-water mark (VmHWM) at the end of each stage.
  fmt::print(stderr,
             "load          {:9.3f} ms  peak {:7.1f} MB\n"
             "bvh build     {:9.3f} ms  peak {:7.1f} MB  ({})\n"
             "pre-pass      {:9.3f} ms                  ({})\n"
             "trace + shade {:9.3f} ms  peak {:7.1f} MB  ({:.2f} Mrays/s)\n"
             "write         {:9.3f} ms  peak {:7.1f} MB\n"
             "non-finite    {:9} pixels\n"
             "image plugin  {}\n"
             "isa           {}\n",
             shared.load_s * 1e3, shared.load_peak_mb, shared.bvh_s * 1e3, shared.bvh_peak_mb,
             shared.fast_bvh ? "fast" : "quality", report.prepass_s * 1e3,
             s.shading == ShadingMode::flat      ? "flat: per face"
             : s.shading == ShadingMode::gouraud ? "gouraud: per vertex"
                                                 : "none needed",
             report.trace_shade_s * 1e3, own.render_peak_mb, rays / report.trace_shade_s * 1e-6, own.write_s * 1e3,
             own.write_peak_mb, report.nonfinite_pixels,
             images.started() ? fmt::format("loaded (OpenImageIO; waited {:.1f} ms)", images.waited_s() * 1e3)
                              : std::string("not loaded (EXR and PNG are written by the core)"),
             report.target.describe());
}

// The primary rays of the frames this process renders, and what they can hit: the
// terms of the BVH choice.
double primary_rays(const RenderJob& job) {
  double rays = 0;
  for (const FrameJob& f : job.frames) {
    const RenderSettings& s = f.settings;
    rays += double(s.camera.width) * s.camera.height * s.supersample * s.supersample;
  }
  return rays;
}
double primitives(const Scene& scene) { return double(scene.triangle_count()) + double(scene.spheres.size()); }

// One frame rendered and written (the image and the preview beside it), with its stages
// for --stats-json.
FrameStats render_one(const RenderCommand& c, const RenderJob& job, const Accel& accel, const FrameJob& f,
                      const SharedStages& shared, ImagePlugin& images, RenderReport& report) {
  Progress progress(!c.quiet);
  const Framebuffer fb =
      render(job.scene, accel, f.settings, &report, [&](size_t done, size_t total) { progress.update(done, total); });
  progress.finish();
  FrameStages own;
  own.render_peak_mb = peak_mb();
  const auto t0 = Clock::now();
  write_frame(f, fb, job.provenance(f, shared.fast_bvh), c.compression, images, c.exposure);
  own.write_s = since(t0);
  own.write_peak_mb = peak_mb();
  report_nonfinite(report, f.output);
  if (c.stats) print_stats(f, fb.pixels(), shared, report, own, images);
  if (!c.quiet) fmt::print(stderr, "wrote {}{}\n", f.output, f.preview.empty() ? "" : " and " + f.preview);
  const RenderSettings& s = f.settings;
  const double rays = double(fb.pixels()) * s.supersample * s.supersample;
  return {f.output, s.camera.width, s.camera.height, s.supersample, shared.fast_bvh ? "fast" : "quality",
          {{"load", shared.load_s, shared.load_peak_mb},
           {"bvh build", shared.bvh_s, shared.bvh_peak_mb},
           {"pre-pass", report.prepass_s, 0},
           {"trace + shade", report.trace_shade_s, own.render_peak_mb},
           {"write", own.write_s, own.write_peak_mb}},
          rays / report.trace_shade_s * 1e-6, report.nonfinite_pixels};
}

}  // namespace

int run_render(const RenderCommand& c, ImagePlugin& images) {
  SharedStages shared;
  auto t0 = Clock::now();
  RenderJob job = load_render_job(request_of(c));
  if (!c.quiet)
    for (const std::string& w : unused_options(c, job)) print_warning(w);  // after the loader's, each once
  // A JPEG needs the image plugin: a missing one is said before any rendering, and the
  // wait for it counts in the load stage.
  if (plugin_writes(c.output) || plugin_writes(c.preview)) images.get();
  shared.load_s = since(t0);
  shared.load_peak_mb = peak_mb();

  if (c.skip_existing) {
    std::erase_if(job.frames, [&](const FrameJob& f) { return already_made(job, f, c.quiet); });
    if (job.frames.empty()) return exit_ok;
  }
  // auto: the build that costs least over the rays of the frames this process renders,
  // after --skip-existing (trace/accel.h's cheapest_build).
  shared.fast_bvh = c.bvh == BvhChoice::fast ||
                    (c.bvh == BvhChoice::automatic && cheapest_build(primary_rays(job), primitives(job.scene)) == BuildQuality::fast);
  t0 = Clock::now();
  const Accel accel(job.scene, shared.fast_bvh ? BuildQuality::fast : BuildQuality::quality);
  shared.bvh_s = since(t0);
  shared.bvh_peak_mb = peak_mb();

  std::vector<FrameStats> frame_stats;
  RenderReport last;
  for (const FrameJob& f : job.frames) {
    RenderReport report;
    frame_stats.push_back(render_one(c, job, accel, f, shared, images, report));
    last = report;
    set_recycled_pages_budget(0);  // the first frame took what the load left it (load_render_job)
  }
  if (!c.stats_json.empty())
    write_machine_output(c.stats_json, stats_json(job.scene.path, last.features, last.kernel, last.target, frame_stats));
  return exit_ok;
}

}  // namespace shadecast::cli
