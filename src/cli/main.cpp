// The command line: `render`, `info` and `mesh`. Knows no part of the equation; it
// wires the loader, the accelerator, the renderer and the writer together, reports
// progress and stage times, and turns every error into one message and a non-zero exit.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include "shadecast/trace/accel.h"
#include "shadecast/base/allocator.h"
#include "shadecast/base/error.h"
#include "shadecast/shade/features.h"
#include "shadecast/io/image_formats.h"
#include "shadecast/io/image_plugin.h"
#include "shadecast/scene/mesh_generator.h"
#include "shadecast/trace/render.h"
#include "shadecast/scene/scene.h"
#include "shadecast/scene/scene_info.h"
#include "shadecast/scene/scene_loader.h"
#include "shadecast/validate/sheet.h"
#ifdef SHADECAST_HAVE_GL
#include "shadecast/validate/validate.h"
#endif

namespace sc = shadecast;

namespace {

// Loaded on a second thread as soon as the subcommand is known (image_plugin.h).
sc::ImagePlugin images;

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A progress bar on stderr, shown only when stderr is a terminal and only once the
// render has taken more than a second (short renders print nothing).
class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled && ::isatty(2)) {
    if (enabled_) thread_ = std::thread([this] { run(); });
  }
  ~Progress() { finish(); }
  void update(size_t done, size_t total) {
    done_.store(done, std::memory_order_relaxed);
    total_.store(total, std::memory_order_relaxed);
  }
  void finish() {
    if (!thread_.joinable()) return;
    stop_ = true;
    thread_.join();
    if (shown_) std::fputs("\r\033[K", stderr);
  }

 private:
  void run() {
    const auto t0 = Clock::now();
    while (!stop_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      const size_t total = total_.load();
      if (stop_ || total == 0 || since(t0) < 1.0) continue;
      const double f = double(done_.load()) / double(total);
      const int width = 40, filled = int(f * width);
      std::fprintf(stderr, "\rrendering [%s%s] %3d%%", std::string(filled, '#').c_str(),
                   std::string(width - filled, ' ').c_str(), int(f * 100));
      std::fflush(stderr);
      shown_ = true;
    }
  }
  bool enabled_;
  std::atomic<bool> stop_{false};
  std::atomic<size_t> done_{0}, total_{0};
  bool shown_ = false;
  std::thread thread_;
};

sc::AovSet parse_aovs(const std::string& list) {
  sc::AovSet a;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item == "z") a.z = true;
    else if (item == "n") a.n = true;
    else if (item == "p") a.p = true;
    else if (item == "id") a.id = true;
    else if (item == "ambient") a.ambient = true;
    else if (item == "diffuse") a.diffuse = true;
    else if (item == "specular") a.specular = true;
    else if (item == "terms") a.ambient = a.diffuse = a.specular = true;
    else if (item == "lights") a.lights = true;
    else if (!item.empty())
      throw sc::InputError(fmt::format(
          "--aov: unknown channel \"{}\" (expected z, n, p, id, ambient, diffuse, specular, terms, lights)", item));
  }
  return a;
}

struct RenderArgs {
  std::string scene, output, preview, shading, specular, aov, kernel = "auto", tile, cameras,
      compression = sc::default_exr_compression, bvh = "auto";
  std::optional<int> frame;
  std::optional<int> width, height, supersample;
  int threads = 0;
  bool quiet = false, stats = false;
};

void check_output(const std::string& path, const char* option) {
  if (!sc::is_supported_image_path(path))
    throw sc::InputError(fmt::format("{}: {}: unknown image format (use .exr, .png or .jpg)", path, option));
}

void make_parent(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
}

// "--tile i/n": part i (0-based) of n bands of rows.
std::pair<int, int> parse_tile(const std::string& text, int height) {
  int i = -1, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d %c %d %c", &i, &slash, &n, &extra) != 3 || slash != '/')
    throw sc::InputError(fmt::format("--tile \"{}\": expected i/n (part i of n, from 0)", text));
  if (n < 1 || n > height || i < 0 || i >= n)
    throw sc::InputError(fmt::format("--tile {}: needs 0 <= i < n <= the image height ({})", text, height));
  return {i, n};
}

// Frame outputs: the run of '#' in the name becomes the zero-padded frame number
// (out/frame_####.exr -> out/frame_0007.exr).
void check_frame_pattern(const std::string& path, const char* option) {
  if (path.find('#') == std::string::npos)
    throw sc::InputError(fmt::format("{}: {}: with --cameras the name needs a run of '#' for the frame number", path, option));
}
std::string frame_path(const std::string& pattern, int frame) {
  const size_t a = pattern.find('#'), b = pattern.find_first_not_of('#', a);
  const size_t width = (b == std::string::npos ? pattern.size() : b) - a;
  return pattern.substr(0, a) + fmt::format("{:0{}}", frame, width) + (b == std::string::npos ? "" : pattern.substr(b));
}

int run_render(const RenderArgs& a) {
  check_output(a.output, "-o");
  if (!a.preview.empty()) check_output(a.preview, "--preview");
  const sc::AovSet aovs = parse_aovs(a.aov);

  auto t0 = Clock::now();
  sc::SceneDesc desc = sc::load_scene(a.scene);
  if (!a.shading.empty()) {
    auto m = sc::parse_shading_mode(a.shading);
    if (!m) throw sc::InputError(fmt::format("--shading: unknown mode \"{}\" (expected none, flat, gouraud or phong)", a.shading));
    desc.shading = *m;
  }
  if (!a.specular.empty()) {
    auto m = sc::parse_specular_model(a.specular);
    if (!m) throw sc::InputError(fmt::format("--specular: unknown model \"{}\" (expected phong or blinn)", a.specular));
    desc.specular_model = *m;
  }
  // --width or --height alone keeps the scene's aspect ratio.
  const double aspect = double(desc.camera.width) / desc.camera.height;
  if (a.width) desc.camera.width = *a.width;
  if (a.height) desc.camera.height = *a.height;
  if (a.width && !a.height) desc.camera.height = std::max(1, int(std::lround(*a.width / aspect)));
  if (a.height && !a.width) desc.camera.width = std::max(1, int(std::lround(*a.height * aspect)));
  if (a.supersample) desc.supersample = *a.supersample;
  // A camera sequence is checked before any work; its frames keep the scene's origin
  // (the first camera's position), so one BVH serves them all.
  std::vector<sc::CameraDesc> cameras;
  if (!a.cameras.empty()) {
    cameras = sc::load_cameras(a.cameras);
    if (a.frame && *a.frame >= int(cameras.size()))
      throw sc::InputError(fmt::format("--frame {}: {} holds {} cameras (frames 0 to {})", *a.frame, a.cameras,
                                       cameras.size(), cameras.size() - 1));
    check_frame_pattern(a.output, "-o");
    if (!a.preview.empty()) check_frame_pattern(a.preview, "--preview");
    desc.camera = cameras[0];
  } else if (a.frame) {
    throw sc::InputError("--frame: needs --cameras (a camera sequence)");
  }
  sc::Scene scene = sc::prepare_scene(std::move(desc), sc::VertexNormals::as_needed);
  if (!a.quiet)
    for (const auto& m : scene.meshes)
      for (const auto& w : m.warnings) fmt::print(stderr, "shadecast: warning: {}: {}\n", m.source, w);
  const double load_s = since(t0);

  t0 = Clock::now();
  // One frame: Embree's fast (Morton) build, 4 to 5 times quicker on a 1M-triangle mesh
  // for a floor about 8% slower; a camera sequence amortises the SAH build (bench/RESULTS.md).
  const bool fast_bvh = a.bvh == "fast" || (a.bvh == "auto" && cameras.size() <= 1);
  const sc::Accel accel(scene, fast_bvh ? sc::BuildQuality::fast : sc::BuildQuality::quality);
  const double bvh_s = since(t0);

  sc::RenderOptions options;
  options.threads = a.threads;
  options.aovs = aovs;
  options.kernel = a.kernel == "generic" ? sc::KernelRequest::generic : sc::KernelRequest::automatic;
  std::optional<std::pair<int, int>> tile;
  if (!a.tile.empty()) tile = parse_tile(a.tile, scene.camera.height);

  // One frame: the scene's camera, or each camera of --cameras (all, or --frame N),
  // every one traced against the BVH built above.
  auto render_frame = [&](const std::string& output, const std::string& preview) {
    if (tile) options.crop = sc::tile_of(scene.camera.width, scene.camera.height, tile->first, tile->second);
    Progress progress(!a.quiet);
    options.on_tile = [&](size_t done, size_t total) { progress.update(done, total); };
    sc::RenderTimes times;
    const sc::Framebuffer fb = sc::render(scene, accel, options, &times);
    progress.finish();

    auto t0 = Clock::now();
    make_parent(output);
    images.get().write_image(output, fb, a.compression);
    if (!preview.empty()) {
      make_parent(preview);
      images.get().write_image(preview, fb, sc::default_exr_compression);
    }
    const double write_s = since(t0);
    if (a.stats) {
      const double rays = double(fb.pixels()) * scene.desc.supersample * scene.desc.supersample;
      const sc::FeatureSet features = sc::derive_features(scene, aovs);
      fmt::print(stderr, "{}", sc::describe_features(features, sc::choose_kernel(features, options.kernel)));
      fmt::print(stderr,
                 "load          {:9.3f} ms\n"
                 "bvh build     {:9.3f} ms  ({})\n"
                 "vertex pass   {:9.3f} ms\n"
                 "trace + shade {:9.3f} ms  ({:.2f} Mrays/s)\n"
                 "write         {:9.3f} ms\n",
                 load_s * 1e3, bvh_s * 1e3, fast_bvh ? "fast" : "quality", times.prepass_s * 1e3, times.trace_shade_s * 1e3,
                 rays / times.trace_shade_s * 1e-6, write_s * 1e3);
    }
    if (!a.quiet) fmt::print(stderr, "wrote {}{}\n", output, preview.empty() ? "" : " and " + preview);
  };

  if (cameras.empty()) {
    render_frame(a.output, a.preview);
    return 0;
  }
  const int first = a.frame.value_or(0), last = a.frame ? *a.frame : int(cameras.size()) - 1;
  for (int f = first; f <= last; ++f) {
    scene.desc.camera = cameras[size_t(f)];
    scene.camera = sc::Camera::from(cameras[size_t(f)], scene.origin);  // origin fixed: the BVH stays valid
    render_frame(frame_path(a.output, f), a.preview.empty() ? "" : frame_path(a.preview, f));
  }
  return 0;
}

int run_validate(const std::string& scene_path, const std::string& modes, const std::string& diff, double max_error,
                 int threads) {
#ifdef SHADECAST_HAVE_GL
  sc::ValidateOptions o;
  o.threads = threads;
  if (modes != "all") {
    o.modes.clear();
    o.fixed_function = false;
    std::stringstream ss(modes);
    std::string item;
    while (std::getline(ss, item, ',')) {
      if (item == "fixed") {
        o.fixed_function = true;
        continue;
      }
      auto m = sc::parse_shading_mode(item);
      if (!m) throw sc::InputError(fmt::format("--mode: unknown mode \"{}\" (expected none, flat, gouraud, phong, fixed or all)", item));
      o.modes.push_back(*m);
    }
  }
  if (!diff.empty()) check_output(diff, "--diff");
  sc::Scene scene = sc::prepare_scene(sc::load_scene(scene_path));
  sc::Rasterizer raster;
  std::string skipped;
  const auto reports = sc::validate(scene, raster, o, &skipped);
  fmt::print("{}: {} x {}, {} triangles; rasterizer: {}\n", scene_path, scene.camera.width, scene.camera.height,
             scene.triangle_count(), raster.renderer());
  fmt::print("{}", sc::format_reports(reports));
  if (!skipped.empty()) fmt::print("{}\n", skipped);
  bool held = true;
  for (const auto& r : reports) held = held && r.holds(max_error);
  if (!diff.empty()) {
    make_parent(diff);
    for (const auto& r : reports) {
      std::string path = diff;
      if (reports.size() > 1) {
        const auto dot = path.rfind('.');
        path = path.substr(0, dot) + "-" + r.label.substr(0, r.label.find(' ')) + path.substr(dot);
      }
      images.get().write_heat_map(r, path);
    }
  }
  fmt::print("bound: max abs <= {:g} and at most 2% coverage disagreement: {}\n", max_error,
             held ? "held" : "EXCEEDED");
  return held ? 0 : 3;
#else
  (void)scene_path, (void)modes, (void)diff, (void)max_error, (void)threads;
  throw std::runtime_error("validate: this build has no OpenGL (libepoxy was not found at build time)");
#endif
}

}  // namespace

int main(int argc, char** argv) {
  // Huge arrays stay on the heap once faulted in (allocator.h): measured on a
  // 1M-triangle OBJ, the parse 12% faster (bench/RESULTS.md, time to image).
  sc::keep_freed_memory();
  CLI::App app{"shadecast: a ray-cast shader for the classic illumination model"};
  app.require_subcommand(1);

  RenderArgs r;
  auto* render = app.add_subcommand("render", "Render a scene file to EXR (or a PNG/JPG preview)");
  render->add_option("scene", r.scene, "Scene file (JSON)")->required();
  render->add_option("-o,--output", r.output, "Output image: .exr (linear float) or .png/.jpg (sRGB preview)")->required();
  render->add_option("--preview", r.preview, "Also write an sRGB PNG/JPG preview of the same frame");
  render->add_option("--shading", r.shading, "Override the shading mode: none, flat, gouraud, phong");
  render->add_option("--specular", r.specular, "Override the specular model: phong, blinn");
  render->add_option("--width", r.width, "Image width (alone: keeps the aspect ratio)")->check(CLI::Range(1, 1 << 16));
  render->add_option("--height", r.height, "Image height (alone: keeps the aspect ratio)")->check(CLI::Range(1, 1 << 16));
  render->add_option("--supersample", r.supersample, "n x n stratified samples per pixel")->check(CLI::Range(1, 64));
  render->add_option("--threads", r.threads, "Worker threads (0 = all cores)")->check(CLI::Range(0, 4096));
  render->add_option("--aov", r.aov, "Extra EXR channels, comma-separated: z,n,p,id,ambient,diffuse,specular,terms,lights");
  render->add_flag("--quiet", r.quiet, "No progress bar, warnings or summary");
  render->add_flag("--stats", r.stats, "Print the feature set, the kernel chosen and the time of each stage");
  render->add_option("--tile", r.tile, "Render part i of n (i/n, from 0): a band of rows, written as an EXR data window");
  render->add_option("--cameras", r.cameras, "A camera sequence (JSON array of cameras): one frame each, one BVH; -o needs '#'s");
  render->add_option("--frame", r.frame, "With --cameras: render only this frame (from 0)")->check(CLI::NonNegativeNumber);
  render->add_option("--exr-compression", r.compression, "Lossless EXR codec: none (default, fastest), rle, zips, zip, piz")
      ->check(CLI::IsMember(sc::exr_compressions()));
  render->add_option("--bvh", r.bvh, "BVH build: auto (fast for one frame, quality for --cameras), fast, quality")
      ->check(CLI::IsMember({"auto", "fast", "quality"}));
  render->add_option("--kernel", r.kernel, "auto: specialised for the scene's features; generic: the general kernel")
      ->check(CLI::IsMember({"auto", "generic"}));

  std::string info_scene;
  auto* info = app.add_subcommand("info", "Describe a scene: counts and what it uses");
  info->add_option("scene", info_scene, "Scene file (JSON)")->required();

  std::string shape, mesh_out;
  size_t triangles = 1000;
  float radius = 1, minor = 0.35f;
  bool no_normals = false;
  auto* mesh = app.add_subcommand("mesh", "Generate a test mesh as OBJ");
  mesh->add_option("shape", shape, "sphere, torus or plane")->required()->check(CLI::IsMember({"sphere", "torus", "plane"}));
  mesh->add_option("-n,--triangles", triangles, "At least this many triangles")->check(CLI::Range(size_t(1), size_t(1) << 28));
  mesh->add_option("--radius", radius, "Sphere radius, torus major radius, plane half-size")->check(CLI::PositiveNumber);
  mesh->add_option("--minor-radius", minor, "Torus tube radius")->check(CLI::PositiveNumber);
  mesh->add_flag("--no-normals", no_normals, "Write no vn lines (the loader then averages normals)");
  mesh->add_option("-o,--output", mesh_out, "Output .obj")->required();

  std::string sheet_scene, sheet_out, sheet_modes;
  bool sheet_terms = false, sheet_error = false;
  std::optional<int> sheet_width;
  int sheet_threads = 0;
  auto* sheet = app.add_subcommand("sheet", "A labelled PNG of the scene per shading mode, per term, or its error");
  sheet->add_option("scene", sheet_scene, "Scene file (JSON)")->required();
  sheet->add_option("-o,--output", sheet_out, "Output .png or .jpg")->required();
  sheet->add_option("--modes", sheet_modes, "Comma-separated shading modes (default none,flat,gouraud,phong; flat,gouraud,phong with --error)");
  auto* terms_flag = sheet->add_flag("--terms", sheet_terms, "Panels ambient | diffuse | specular | final for the scene's mode");
  sheet->add_flag("--error", sheet_error, "Per mode, the difference against Phong at 4x4 supersampling, false-coloured")->excludes(terms_flag);
  sheet->add_option("--width", sheet_width, "Panel width (keeps the aspect ratio)")->check(CLI::Range(16, 8192));
  sheet->add_option("--threads", sheet_threads, "Worker threads (0 = all cores)")->check(CLI::Range(0, 4096));

  std::string val_scene, val_modes = "all", val_diff;
  double val_max_error = 1e-4;
  int val_threads = 0;
  auto* validate = app.add_subcommand("validate", "Compare the ray caster with an OpenGL rasterizer, pixel by pixel");
  validate->add_option("scene", val_scene, "Scene file (JSON)")->required();
  validate->add_option("--mode", val_modes, "Comma-separated: none, flat, gouraud, phong, fixed (Mesa's fixed function), or all");
  validate->add_option("--diff", val_diff, "Write a false-colour heat map of |ray - raster| (PNG; one per mode, suffixed)");
  validate->add_option("--max-error", val_max_error, "Bound on the max abs error over compared pixels (exit 3 above it)")->check(CLI::NonNegativeNumber);
  validate->add_option("--threads", val_threads, "Ray-caster threads (0 = all cores)")->check(CLI::Range(0, 4096));

  CLI11_PARSE(app, argc, argv);
  if (*render || *sheet || *validate) images.start();  // hidden behind the scene's parse

  try {
    if (*render) return run_render(r);
    if (*info) {
      const sc::Scene scene = sc::prepare_scene(sc::load_scene(info_scene));
      const sc::FeatureSet features = sc::derive_features(scene);
      fmt::print("{}{}", sc::describe_scene(scene), sc::describe_features(features, sc::choose_kernel(features)));
      return 0;
    }
    if (*sheet) {
      check_output(sheet_out, "-o");
      if (sc::ends_with_exr(sheet_out)) throw sc::InputError(fmt::format("{}: -o: a sheet is a .png or .jpg", sheet_out));
      sc::SheetOptions o;
      o.kind = sheet_terms ? sc::SheetKind::terms : sheet_error ? sc::SheetKind::error : sc::SheetKind::modes;
      if (sheet_error) o.modes = {sc::ShadingMode::flat, sc::ShadingMode::gouraud, sc::ShadingMode::phong};
      if (!sheet_modes.empty()) {
        o.modes.clear();
        std::stringstream ss(sheet_modes);
        std::string item;
        while (std::getline(ss, item, ',')) {
          auto m = sc::parse_shading_mode(item);
          if (!m) throw sc::InputError(fmt::format("--modes: unknown mode \"{}\" (expected none, flat, gouraud or phong)", item));
          o.modes.push_back(*m);
        }
      }
      o.threads = sheet_threads;
      sc::SceneDesc desc = sc::load_scene(sheet_scene);
      if (sheet_width) {
        desc.camera.height = std::max(1, int(std::lround(double(*sheet_width) * desc.camera.height / desc.camera.width)));
        desc.camera.width = *sheet_width;
      }
      sc::Scene scene = sc::prepare_scene(std::move(desc));
      make_parent(sheet_out);
      for (const auto& p : images.get().make_sheet(scene, o, sheet_out)) fmt::print("{}\n", p.label);
      return 0;
    }
    if (*validate) return run_validate(val_scene, val_modes, val_diff, val_max_error, val_threads);
    if (*mesh) {
      sc::Mesh m = shape == "sphere" ? sc::make_uv_sphere(triangles, radius)
                   : shape == "torus" ? sc::make_torus(triangles, radius, minor)
                                      : sc::make_plane(triangles, radius);
      make_parent(mesh_out);
      sc::write_obj(m, mesh_out, !no_normals);
      fmt::print(stderr, "wrote {} ({} triangles, {} vertices)\n", mesh_out, m.triangles.size(), m.positions.size());
      return 0;
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "shadecast: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
