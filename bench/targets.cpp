// SPDX-License-Identifier: Apache-2.0
// The targets of "leave out what a scene does not need" (bench/RESULTS.md, first
// section), each a ratio of two measurements taken in this one run, interleaved:
//   - primary rays: rtcIntersect16 coherent vs without the flag vs rtcIntersect1;
//   - trace + shade per shading mode as a ratio to the Embree-only floor, specialised
//     and generic kernels;
//   - a diffuse-only directional scene, generic over specialised;
//   - pixel-light evaluations per second with 256 lights;
//   - time to image: the whole `shadecast render` process against tinyobjloader alone
//     parsing the same OBJ (the call, and a process doing nothing else), with the
//     stages, the BVH build quality and the EXR compression measured.
//
//   build/bench/targets [--out FILE] [--repeats R] [--smoke]
//   build/bench/targets --bvh [--repeats R]     (Accel's builds against Embree's own)
//   build/bench/targets --profile MODE [--profile-threads 1]   (40 frames for perf record;
//                           with one thread also the CPU-time ratio, the least noisy)
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>

#include <CLI/CLI.hpp>
#include <embree3/rtcore.h>
#include <tbb/global_control.h>

#include "bench_util.h"
#include "trace/accel.h"
#include "base/allocator.h"
#include "base/atomic_file.h"
#include "io/frame_image.h"
#include "io/image_files.h"
#include "io/image_formats.h"
#include "scene/mesh_generator.h"
#include "trace/render.h"

extern char** environ;
using namespace shadecast;

namespace {

int repeats = 5;
bool all_finite = true;

// The summary table at the top: one row per target of the issue.
struct Target {
  std::string what, required;
  double measured;
  bool met;
  std::string shown;  // the measured value as printed
};
std::vector<Target> targets;

bench::Report emit;

double checked(double v) {
  all_finite = all_finite && std::isfinite(v) && v > 0;
  return v;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

SceneDesc sphere_scene(size_t triangles, int w, int h) { return bench::sphere_scene(triangles, w, h, "targets"); }

// The scene's own settings on `threads` threads.
RenderSettings threads_of(const Scene& s, int threads) {
  RenderSettings o = s.settings;
  o.threads = threads;
  return o;
}

struct Frame {
  double frame_ms, floor_ms;
  double ratio() const { return checked(frame_ms / floor_ms); }
};

// Medians of `repeats` frames (pre-pass + trace + shade) and floors, interleaved; the
// kernel name is the one the renderer reports it used.
Frame measure(const Scene& s, const Accel& accel, RenderSettings o, KernelRequest kernel, int threads,
              std::string* kernel_used = nullptr) {
  std::vector<double> frame, floor;
  o.threads = threads;
  o.kernel = kernel;
  for (int r = 0; r < repeats; ++r) {
    RenderReport t;
    (void)render(s, accel, o, &t);
    frame.push_back((t.prepass_s + t.trace_shade_s) * 1e3);
    floor.push_back(trace_only(s, accel, o) * 1e3);
    if (kernel_used) *kernel_used = t.kernel.name();
  }
  return {bench::median(frame), bench::median(floor)};
}

// Runs a command, returns its wall time in ms (start to exit) or -1 if it failed.
double run_ms(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  waitpid(pid, &status, 0);
  const double ms = ms_since(t0);
  posix_spawn_file_actions_destroy(&actions);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? ms : -1;
}

// The parse call's time as the parse-only process reports it: measured in a fresh
// process, so this (warm, long-running) benchmark's heap does not flatter it.
double parse_only_ms(const std::string& exe, const std::string& obj) {
  std::FILE* p = popen((exe + " '" + obj + "'").c_str(), "r");
  if (!p) return -1;
  double ms = -1;
  if (std::fscanf(p, "parse_ms %lf", &ms) != 1) ms = -1;
  while (std::fgetc(p) != EOF) {
  }
  return pclose(p) == 0 ? ms : -1;
}

// Embree's own build of the mesh's triangles, none of shadecast around it: a device,
// a scene, one triangle geometry over the same shared buffers, committed (item 3 of
// issue 34: Accel's fast build against this). `flags`, `quality` and `config` as
// rtcSetSceneFlags, rtcSetSceneBuildQuality and rtcNewDevice take them.
double embree_build_ms(const Mesh& m, RTCSceneFlags flags, RTCBuildQuality quality, const char* config) {
  const auto t0 = std::chrono::steady_clock::now();
  RTCDevice device = rtcNewDevice(config);
  RTCScene scene = rtcNewScene(device);
  rtcSetSceneFlags(scene, flags);
  rtcSetSceneBuildQuality(scene, quality);
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(g, quality);
  rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, m.positions.data(), 0, sizeof(Vec3),
                             m.positions.size());
  rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, m.triangles.data(), 0, sizeof(Triangle),
                             m.triangles.size());
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(scene);
  const double ms = ms_since(t0);
  rtcReleaseScene(scene);
  rtcReleaseDevice(device);
  return ms;
}

// --bvh: Accel's builds against Embree's own, interleaved, medians of `repeats` x 3.
void compare_builds(const Scene& s, int threads, int repeats) {
  struct Row {
    const char* name;
    std::function<double()> build;
    std::vector<double> ms;
  };
  const Mesh& m = s.meshes.at(0);
  const auto accel_ms = [&](BuildQuality q) {
    const auto t0 = std::chrono::steady_clock::now();
    const Accel a(s, q);
    return ms_since(t0);
  };
  std::vector<Row> rows = {
      {"Accel, fast (RTC_BUILD_QUALITY_LOW, robust)", [&] { return accel_ms(BuildQuality::fast); }, {}},
      {"Embree alone, LOW, robust", [&] { return embree_build_ms(m, RTC_SCENE_FLAG_ROBUST, RTC_BUILD_QUALITY_LOW, nullptr); }, {}},
      {"Embree alone, LOW, no flags", [&] { return embree_build_ms(m, RTC_SCENE_FLAG_NONE, RTC_BUILD_QUALITY_LOW, nullptr); }, {}},
      {"Embree alone, LOW, robust + compact",
       [&] { return embree_build_ms(m, RTCSceneFlags(RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_COMPACT), RTC_BUILD_QUALITY_LOW, nullptr); }, {}},
      {"Embree alone, LOW, robust, device hugepages=1",
       [&] { return embree_build_ms(m, RTC_SCENE_FLAG_ROBUST, RTC_BUILD_QUALITY_LOW, "hugepages=1"); }, {}},
      {"Accel, quality (RTC_BUILD_QUALITY_MEDIUM, robust)", [&] { return accel_ms(BuildQuality::quality); }, {}},
      {"Embree alone, MEDIUM, robust", [&] { return embree_build_ms(m, RTC_SCENE_FLAG_ROBUST, RTC_BUILD_QUALITY_MEDIUM, nullptr); }, {}},
  };
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
  for (int r = 0; r < 3 * repeats; ++r)
    for (Row& row : rows) row.ms.push_back(row.build());
  std::printf("| build (%zu triangles, %d threads, medians of %d, interleaved) | ms | / Embree alone, same quality |\n|---|---|---|\n",
              m.triangles.size(), threads, 3 * repeats);
  for (Row& row : rows) {
    const bool fast = std::string(row.name).find("MEDIUM") == std::string::npos;
    const double own = bench::median(rows[fast ? 1 : 6].ms);
    std::printf("| %s | %.1f | %.2f |\n", row.name, bench::median(row.ms), bench::median(row.ms) / own);
  }
}

// The calling thread's CPU time in ms. With --profile-threads 1 a frame runs on that
// thread alone (a one-thread arena, render.cpp), so the time other processes take from
// the core does not count: on a shared machine the least noisy measure of the work.
double thread_cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

double minimum(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

// --profile: 40 frames of the reference scene in `mode`, for perf record, and a floor
// every second frame; the medians and minimums of both (the minimums are the least
// disturbed on a shared machine) and the frame's pre-pass; with one thread also their
// CPU times (thread_cpu_ms: the whole render() and trace_only() calls, the frame plan
// and the framebuffer included).
void profile_frames(const Scene& base, const Accel& accel, const std::string& mode, int threads) {
  RenderSettings o = base.settings;
  o.shading = value_named<ShadingMode>(mode).value_or(ShadingMode::phong);
  o.threads = threads;
  std::vector<double> frame, floor, frame_cpu, floor_cpu, prepass;
  for (int i = 0; i < 40; ++i) {
    RenderReport t;
    double c0 = thread_cpu_ms();
    (void)render(base, accel, o, &t);
    frame_cpu.push_back(thread_cpu_ms() - c0);
    frame.push_back((t.prepass_s + t.trace_shade_s) * 1e3);
    prepass.push_back(t.prepass_s * 1e3);
    if (i % 2 != 0) continue;
    c0 = thread_cpu_ms();
    floor.push_back(trace_only(base, accel, o) * 1e3);
    floor_cpu.push_back(thread_cpu_ms() - c0);
  }
  const double mf = bench::median(frame), ml = bench::median(floor), nf = minimum(frame), nl = minimum(floor);
  std::printf("%s: frame %.1f ms (pre-pass %.1f), floor %.1f ms, ratio %.3f (medians); frame %.1f, floor %.1f, "
              "ratio %.3f (minimums)",
              mode.c_str(), mf, bench::median(prepass), ml, mf / ml, nf, nl, nf / nl);
  if (threads == 1) {
    const double cf = bench::median(frame_cpu), cl = bench::median(floor_cpu);
    std::printf("; CPU: frame %.1f ms, floor %.1f ms, ratio %.3f (medians), ratio %.3f (minimums)", cf, cl, cf / cl,
                minimum(frame_cpu) / minimum(floor_cpu));
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"shadecast: the targets of the specialised kernels"};
  std::string out_path = "targets.md", parse_only_exe = SHADECAST_PARSE_ONLY, shadecast_exe = SHADECAST_EXE;
  bool smoke = false;
  std::string profile;
  bench::add_harness_options(app, &out_path, repeats, smoke);
  bool bvh = false;
  app.add_flag("--bvh", bvh, "Only: Accel's BVH builds against Embree's own build of the same triangles");
  app.add_option("--profile", profile, "Only render the reference scene in this shading mode, 40 frames, for perf record");
  int profile_threads = 2;
  app.add_option("--profile-threads", profile_threads, "--profile's threads (1: a shared machine's noise shows less)");
  CLI11_PARSE(app, argc, argv);
  keep_freed_memory();  // the command line's allocation policy (allocator.h)
  if (smoke) repeats = 1;
  const int W = smoke ? 64 : 1920, H = smoke ? 36 : 1080, T = 2;
  const size_t tris = smoke ? 2000 : 1000000;
  const MeshSource source = bench::uv_sphere_source();

  const Scene base = prepare_scene(sphere_scene(tris, W, H), source);
  if (bvh) {
    compare_builds(base, T, repeats);
    return 0;
  }
  const Accel accel(base);
  if (!profile.empty()) {  // perf record -g build/bench/targets --profile phong
    profile_frames(base, accel, profile, profile_threads);
    return 0;
  }
  emit("Machine: {}; Embree chose {}. {} x {}, {} triangles, {} threads; each number is the median of {} "
       "frames, every ratio taken from measurements interleaved in this run.\n\n",
       bench::machine(), accel.isa(), W, H, base.triangle_count(), T, repeats);

  // Primary rays.
  {
    std::vector<double> t[3];
    const RayMode modes[3] = {RayMode::packet16_coherent, RayMode::packet16, RayMode::single};
    for (int r = 0; r < repeats; ++r)
      for (int m = 0; m < 3; ++m) t[m].push_back(trace_only(base, accel, threads_of(base, T), modes[m]) * 1e3);
    const double c = bench::median(t[0]), p = bench::median(t[1]), s = bench::median(t[2]);
    emit("### Primary rays (the floor: Embree alone, the renderer's rays)\n\n| ray mode | ms | Mrays/s | rtcIntersect1 / this |\n|---|---|---|---|\n"
         "| rtcIntersect16, coherent flag, 4x4 blocks (used) | {:.1f} | {:.1f} | {:.2f} |\n"
         "| rtcIntersect16, no flag | {:.1f} | {:.1f} | {:.2f} |\n"
         "| rtcIntersect1 | {:.1f} | {:.1f} | 1.00 |\n\n",
         c, W * H / c / 1e3, checked(s / c), p, W * H / p / 1e3, checked(s / p), s, W * H / s / 1e3);
  }
  // Trace + shade per mode.
  {
    emit("### Trace + shade against the floor (pre-pass included; target Phong <= 1.25, flat and Gouraud <= 1.15)\n\n"
         "| mode | kernel | frame ms | floor ms | ratio to floor | generic ratio | generic ratio / ratio |\n|---|---|---|---|---|---|---|\n");
    for (ShadingMode m : {ShadingMode::phong, ShadingMode::gouraud, ShadingMode::flat, ShadingMode::none}) {
      RenderSettings o = base.settings;
      o.shading = m;
      std::string kernel;
      const Frame fast = measure(base, accel, o, KernelRequest::automatic, T, &kernel);
      const Frame slow = measure(base, accel, o, KernelRequest::generic, T);
      const double bound = m == ShadingMode::phong ? 1.25 : 1.15;
      if (m != ShadingMode::none)
        targets.push_back({fmt::format("trace + shade / floor, {}", to_string(m)), fmt::format("<= {:.2f}", bound),
                           fast.ratio(), fast.ratio() <= bound, fmt::format("{:.2f}", fast.ratio())});
      emit("| {} | {} | {:.1f} | {:.1f} | {:.2f} | {:.2f} | {:.2f} |\n", to_string(m),
           kernel, fast.frame_ms, fast.floor_ms, fast.ratio(), slow.ratio(),
           checked(slow.ratio() / fast.ratio()));
    }
    emit("\n");
  }
  // The recomputed hit (issue 30): the same frames with Embree's own t, u, v and with
  // them recomputed in double (trace/exact_hit.h), render by render, both kernels.
  {
    const Accel embree_values(base, BuildQuality::quality, CpuTarget::from_environment(), HitValues::embree);
    emit("### The recomputed hit: trace + shade with it against Embree's own hit values (target <= 1.03)\n\n"
         "| mode | kernel | Embree's values ms | recomputed ms | recomputed / Embree's |\n|---|---|---|---|---|\n");
    double worst = 0;
    for (ShadingMode m : {ShadingMode::phong, ShadingMode::gouraud, ShadingMode::flat, ShadingMode::none})
      for (KernelRequest k : {KernelRequest::automatic, KernelRequest::generic}) {
        RenderSettings o = threads_of(base, T);
        o.shading = m;
        o.kernel = k;
        std::vector<double> plain, exact;
        for (int r = 0; r < 2 * repeats + 1; ++r)  // more repeats: the difference is small
          for (const Accel* a : {&embree_values, &accel}) {
            RenderReport t;
            (void)render(base, *a, o, &t);
            (a == &accel ? exact : plain).push_back((t.prepass_s + t.trace_shade_s) * 1e3);
          }
        const double ratio = checked(bench::median(exact) / bench::median(plain));
        worst = std::max(worst, ratio);
        emit("| {} | {} | {:.1f} | {:.1f} | {:.3f} |\n", to_string(m),
             k == KernelRequest::generic ? "generic" : "specialised", bench::median(plain), bench::median(exact), ratio);
      }
    targets.push_back({"recomputed hit / Embree's hit values, trace + shade, worst mode and kernel", "<= 1.03", worst,
                       worst <= 1.03, fmt::format("{:.3f}", worst)});
    emit("\n");
  }
  // Diffuse-only, one directional light.
  {
    SceneDesc d = sphere_scene(tris, W, H);
    d.objects[0].material->ks = {0, 0, 0};
    d.lights = {d.lights[1]};  // the directional one
    const Scene s = prepare_scene(d, source);
    const Accel a(s);
    std::string kernel;
    const Frame fast = measure(s, a, s.settings, KernelRequest::automatic, T, &kernel);
    const Frame slow = measure(s, a, s.settings, KernelRequest::generic, T);
    // Each kernel's frames are normalised by the floor measured interleaved with them,
    // so a change in the machine's load between the two series cancels.
    const double speedup = slow.ratio() / fast.ratio();
    targets.push_back({"diffuse-only directional scene, generic / specialised", ">= 1.30", speedup, speedup >= 1.3,
                       fmt::format("{:.2f}", speedup)});
    emit("### Diffuse-only, one directional light, Phong shading (target: generic / specialised >= 1.3)\n\n"
         "| kernel | frame ms | ratio to floor |\n|---|---|---|\n| {} | {:.1f} | {:.2f} |\n| generic | {:.1f} | {:.2f} |\n\n"
         "Generic / specialised (each frame time over its own interleaved floor): **{:.2f}**.\n\n",
         kernel, fast.frame_ms, fast.ratio(), slow.frame_ms, slow.ratio(),
         checked(speedup));
  }
  // 256 lights.
  {
    SceneDesc d = sphere_scene(tris, W, H);
    std::mt19937 rng(5);
    const size_t n = smoke ? 20 : 256;
    d.lights = bench::point_lights(n, rng);
    const Scene s = prepare_scene(d, source);
    const Accel a(s);
    const int saved = repeats;
    repeats = std::min(repeats, 3);
    std::string kernel;
    const Frame fast = measure(s, a, s.settings, KernelRequest::automatic, T, &kernel);
    const Frame slow = measure(s, a, s.settings, KernelRequest::generic, T);
    repeats = saved;
    const double evals = double(W) * H * double(n);
    const double rate = evals / (fast.frame_ms / 1e3);
    targets.push_back({fmt::format("{} lights: pixel-light evaluations / s, whole frame", n), ">= 1e9", rate, rate >= 1e9,
                       fmt::format("{:.3g}", rate)});
    emit("### {} point lights, Phong (target >= 1e9 pixel-light evaluations per second)\n\n"
         "| kernel | frame ms | pixel-light evaluations / s (whole frame) |\n|---|---|---|\n"
         "| {} | {:.1f} | {:.3g} |\n| generic | {:.1f} | {:.3g} |\n\n",
         n, kernel, fast.frame_ms, checked(evals / (fast.frame_ms / 1e3)),
         slow.frame_ms, checked(evals / (slow.frame_ms / 1e3)));
  }
  // Time to image.
  {
    const auto dir = std::filesystem::temp_directory_path() / fmt::format("shadecast-targets-{}", ::getpid());
    std::filesystem::create_directories(dir);
    const std::string obj = (dir / "sphere.obj").string(), scene = (dir / "scene.json").string();
    write_obj(make_uv_sphere(tris, 1.0f), obj, true);
    std::ofstream(scene) << fmt::format(R"({{"camera": {{"position": [0, 0, 2.45], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 45, "width": {}, "height": {}}},
 "ambient": [0.05, 0.05, 0.05],
 "objects": [{{"mesh": "sphere.obj", "material": {{"ka": [1, 1, 1], "kd": [0.7, 0.3, 0.2], "ks": [0.5, 0.5, 0.5], "ns": 50}}}}],
 "lights": [{{"type": "point", "position": [3, 4, 5], "color": [0.9, 0.85, 0.8], "attenuation": [1, 0.02, 0]}},
            {{"type": "directional", "direction": [-1, -0.5, -1], "color": [0.25, 0.25, 0.3]}},
            {{"type": "spot", "position": [-1, 5, 2], "direction": [0.2, -1, -0.4], "cutoff_deg": 35, "exponent": 6, "color": [0.8, 0.7, 0.5]}}]}})",
                                        W, H);
    std::vector<double> whole, call, process;
    const std::string image = (dir / "out.exr").string();
    for (int r = 0; r < std::max(3, repeats); ++r) {
      call.push_back(parse_only_ms(parse_only_exe, obj));
      process.push_back(run_ms({parse_only_exe, obj}));
      whole.push_back(run_ms({shadecast_exe, "render", scene, "-o", image, "--quiet", "--threads", std::to_string(T)}));
    }
    const double w = bench::median(whole), c = bench::median(call), p = bench::median(process);
    targets.push_back({"time to image / a tinyobjloader-only process (start to exit)", "<= 1.50", w / p, w / p <= 1.5,
                       fmt::format("{:.2f}", w / p)});
    targets.push_back({"time to image / the tinyobjloader parse call alone", "<= 1.50", w / c, w / c <= 1.5,
                       fmt::format("{:.2f}", w / c)});
    emit("### Time to image (target: whole render <= 1.5 x tinyobjloader alone)\n\n"
         "`shadecast render` of the scene above from an OBJ ({:.0f} MB), start to exit, against tinyobjloader parsing the "
         "same file with shadecast's options, medians of {} runs:\n\n| measurement | ms | whole render / this |\n|---|---|---|\n"
         "| `shadecast render`, start to exit | {:.0f} | 1.00 |\n"
         "| a process that only parses the OBJ with tinyobjloader, start to exit | {:.0f} | {:.2f} |\n"
         "| the tinyobjloader parse call alone (timed inside that process) | {:.0f} | {:.2f} |\n"
         "| `shadecast --help` (process start and exit: the shared libraries OpenImageIO pulls in) | {:.0f} | |\n\n",
         double(std::filesystem::file_size(obj)) / 1e6, std::max(3, repeats), w, p, checked(w / p), c,
         checked(w / c), run_ms({shadecast_exe, "--help"}));

    // BVH build quality: build time and the floor it gives.
    const Scene s = prepare_scene(sphere_scene(tris, W, H), source);
    double build[2], trace[2];
    for (int q = 0; q < 2; ++q) {
      std::vector<double> b, t;
      for (int r = 0; r < 3; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        const Accel a(s, q == 0 ? BuildQuality::quality : BuildQuality::fast);
        b.push_back(ms_since(t0));
        t.push_back(trace_only(s, a, threads_of(s, T)) * 1e3);
      }
      build[q] = bench::median(b);
      trace[q] = bench::median(t);
    }
    emit("BVH build quality (same scene, {} threads):\n\n| build | build ms | floor ms | build + one floor |\n|---|---|---|---|\n"
         "| quality (SAH, RTC_BUILD_QUALITY_MEDIUM) | {:.0f} | {:.1f} | {:.0f} |\n"
         "| fast (Morton, RTC_BUILD_QUALITY_LOW) | {:.0f} | {:.1f} | {:.0f} |\n\n",
         T, build[0], trace[0], build[0] + trace[0], build[1], trace[1], build[1] + trace[1]);

    // EXR compression of the rendered frame: write time and size.
    const Framebuffer fb = render(s, accel, threads_of(s, T));
    emit("EXR compression of that frame (RGBA float, lossless codecs):\n\n| compression | write ms | MB |\n|---|---|---|\n");
    for (const std::string& c : exr_compressions()) {
      std::vector<double> t;
      for (int r = 0; r < 3; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        write_frame(image, fb, c);
        t.push_back(ms_since(t0));
      }
      emit("| {}{} | {:.0f} | {:.1f} |\n", c, c == default_exr_compression ? " (default)" : "", bench::median(t),
           double(std::filesystem::file_size(image)) / 1e6);
    }
    // What an uncompressed write cannot go below: the frame's bytes through the same
    // checked, atomic path in one write (the copy into the page cache), and the copy of
    // the framebuffer into its Image (frame_image), which write_frame includes.
    {
      std::vector<double> copy, make;
      for (int r = 0; r < 3; ++r) {
        auto t0 = std::chrono::steady_clock::now();
        const Image img = frame_image(fb);
        make.push_back(ms_since(t0));
        const std::string floor_path = (dir / "floor.bin").string();
        t0 = std::chrono::steady_clock::now();
        write_atomically(floor_path, [&](const std::string& tmp) {
          CheckedFile f(tmp, floor_path);
          f.write_at(img.words.data(), img.words.size() * sizeof(uint32_t), 0);
          f.close_or_throw();
        });
        copy.push_back(ms_since(t0));
      }
      emit("| floor: the same bytes in one checked write | {:.0f} | {:.1f} |\n"
           "| of which write_frame's copy into an Image (frame_image) | {:.0f} | |\n",
           bench::median(copy), double(fb.pixels() * 16) / 1e6, bench::median(make));
    }
    emit("\n");
    std::filesystem::remove_all(dir);
  }
  std::string summary = "| target | required | measured | met |\n|---|---|---|---|\n";
  for (const Target& t : targets)
    summary += fmt::format("| {} | {} | {} | {} |\n", t.what, t.required, t.shown, t.met ? "yes" : "**no**");
  summary += "\nReproduce: `build/bench/targets --out bench/results/targets.md` (about 3 minutes; the details follow).\n\n";
  std::fputs(summary.c_str(), stdout);
  emit.text = summary + emit.text;
  std::FILE* f = std::fopen(out_path.c_str(), "w");
  if (!f) return 1;
  std::fputs(emit.text.c_str(), f);
  std::fclose(f);
  if (!all_finite) {
    std::fprintf(stderr, "targets: a measurement failed or was not a finite positive number\n");
    return 2;
  }
  return 0;
}
