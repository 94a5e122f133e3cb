#include "shadecast/cli/options.h"

#include <cmath>
#include <cstdio>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "shadecast/base/error.h"
#include "shadecast/cli/exit_codes.h"
#include "shadecast/io/image_formats.h"

namespace shadecast::cli {
namespace {

void check_image_path(const std::string& path, const char* option) {
  if (!is_supported_image_path(path))
    throw InputError(fmt::format("{}: {}: unknown image format (use .exr, .png or .jpg)", path, option));
}

// "--tile i/n": part i (0-based) of n bands of rows. That n is at most the image
// height is checked once the scene is loaded.
std::pair<int, int> parse_tile(const std::string& text) {
  int i = -1, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d %c %d %c", &i, &slash, &n, &extra) != 3 || slash != '/' || n < 1 || i < 0 ||
      i >= n)
    throw InputError(fmt::format("--tile {}: expected i/n, part i of n bands (0 <= i < n)", text));
  return {i, n};
}

void check_frame_pattern(const std::string& path, const char* option) {
  if (path.find('#') == std::string::npos)
    throw InputError(fmt::format("{}: {}: with --cameras the name needs a run of '#' for the frame number", path, option));
}

// The values CLI11 collects, before they are checked into a Command.
struct RenderArgs {
  std::string scene, output, preview, shading, specular, aov, kernel = "auto", tile, cameras,
      compression = default_exr_compression, bvh = "auto";
  std::optional<int> frame, width, height, supersample;
  int threads = 0;
  bool quiet = false, stats = false;
  std::string stats_json;
};

RenderCommand render_command(const RenderArgs& a) {
  RenderCommand c;
  c.scene = a.scene;
  c.output = a.output;
  c.preview = a.preview;
  check_image_path(c.output, "-o");
  if (!c.preview.empty()) check_image_path(c.preview, "--preview");
  if (!a.shading.empty()) c.overrides.shading = parse_shading_option(a.shading, "--shading");
  if (!a.specular.empty()) c.overrides.specular_model = parse_specular_option(a.specular);
  c.overrides.width = a.width;
  c.overrides.height = a.height;
  c.overrides.supersample = a.supersample;
  c.overrides.threads = a.threads;
  c.aovs = parse_aov_option(a.aov);
  c.kernel = a.kernel == "generic" ? KernelRequest::generic : KernelRequest::automatic;
  if (!a.tile.empty()) c.tile = parse_tile(a.tile);
  c.cameras = a.cameras;
  c.frame = a.frame;
  if (c.frame && c.cameras.empty()) throw InputError("--frame: needs --cameras (a camera sequence)");
  if (!c.cameras.empty()) {
    check_frame_pattern(c.output, "-o");
    if (!c.preview.empty()) check_frame_pattern(c.preview, "--preview");
  }
  c.compression = a.compression;
  c.bvh = a.bvh == "fast" ? BvhChoice::fast : a.bvh == "quality" ? BvhChoice::quality : BvhChoice::automatic;
  c.quiet = a.quiet;
  c.stats = a.stats;
  c.stats_json = a.stats_json;
  return c;
}

}  // namespace

std::string frame_path(const std::string& pattern, int frame) {
  const size_t a = pattern.find('#'), b = pattern.find_first_not_of('#', a);
  const size_t width = (b == std::string::npos ? pattern.size() : b) - a;
  return pattern.substr(0, a) + fmt::format("{:0{}}", frame, width) + (b == std::string::npos ? "" : pattern.substr(b));
}

std::variant<Command, int> parse_command_line(int argc, char** argv) {
  CLI::App app{"shadecast: a ray-cast shader for the classic illumination model"};
  app.set_version_flag("--version", "shadecast " SHADECAST_VERSION);
  app.require_subcommand(1);

  RenderArgs r;
  auto* render = app.add_subcommand("render", "Render a scene file to EXR (or a PNG/JPG preview)");
  render->add_option("scene", r.scene, "Scene file (JSON)")->required();
  render->add_option("-o,--output", r.output, "Output image: .exr (linear float) or .png/.jpg (sRGB preview)")->required();
  render->add_option("--preview", r.preview, "Also write an sRGB PNG/JPG preview of the same frame");
  render->add_option("--shading", r.shading, "Override the shading mode: none, flat, gouraud, phong");
  render->add_option("--specular", r.specular, "Override the specular model: phong, blinn");
  render->add_option("--width", r.width, "Image width (alone: keeps the aspect ratio)")->check(CLI::Range(1, max_image_side));
  render->add_option("--height", r.height, "Image height (alone: keeps the aspect ratio)")->check(CLI::Range(1, max_image_side));
  render->add_option("--supersample", r.supersample, "n x n stratified samples per pixel")->check(CLI::Range(1, max_supersample));
  render->add_option("--threads", r.threads, "Worker threads (0 = all cores)")->check(CLI::Range(0, max_threads));
  render->add_option("--aov", r.aov, "Extra EXR channels, comma-separated: z,n,p,id,ambient,diffuse,specular,terms,lights");
  render->add_flag("--quiet", r.quiet, "No progress bar, warnings or summary");
  render->add_flag("--stats", r.stats, "Print the feature set, the kernel used and the time of each stage");
  render->add_option("--stats-json", r.stats_json, "Write the feature set, the kernel and each stage's time and peak memory as JSON");
  render->add_option("--tile", r.tile, "Render part i of n (i/n, from 0): a band of rows, written as an EXR data window");
  render->add_option("--cameras", r.cameras, "A camera sequence (JSON array of cameras): one frame each, one BVH; -o needs '#'s");
  render->add_option("--frame", r.frame, "With --cameras: render only this frame (from 0)")->check(CLI::NonNegativeNumber);
  render->add_option("--exr-compression", r.compression, "Lossless EXR codec: none (default, fastest), rle, zips, zip, piz")
      ->check(CLI::IsMember(exr_compressions()));
  render->add_option("--bvh", r.bvh, "BVH build: auto (fast for one frame, quality for --cameras), fast, quality")
      ->check(CLI::IsMember({"auto", "fast", "quality"}));
  render->add_option("--kernel", r.kernel, "auto: specialised for the scene's features; generic: the general kernel")
      ->check(CLI::IsMember({"auto", "generic"}));

  InfoCommand info_cmd;
  auto* info = app.add_subcommand("info", "Describe a scene: counts and what it uses");
  info->add_option("scene", info_cmd.scene, "Scene file (JSON)")->required();
  info->add_flag("--json", info_cmd.json, "Print it as JSON");

  MeshCommand mesh_cmd;
  bool no_normals = false;
  auto* mesh = app.add_subcommand("mesh", "Generate a test mesh as OBJ");
  mesh->add_option("shape", mesh_cmd.shape, "sphere, torus or plane")->required()->check(CLI::IsMember({"sphere", "torus", "plane"}));
  mesh->add_option("-n,--triangles", mesh_cmd.triangles, "At least this many triangles")
      ->check(CLI::Range(size_t(1), size_t(1) << 28));
  mesh->add_option("--radius", mesh_cmd.radius, "Sphere radius, torus major radius, plane half-size")->check(CLI::PositiveNumber);
  mesh->add_option("--minor-radius", mesh_cmd.minor_radius, "Torus tube radius")->check(CLI::PositiveNumber);
  mesh->add_flag("--no-normals", no_normals, "Write no vn lines (the loader then averages normals)");
  mesh->add_option("-o,--output", mesh_cmd.output, "Output .obj")->required();

  SheetCommand sheet_cmd;
  std::string sheet_modes;
  bool sheet_terms = false, sheet_error = false;
  auto* sheet = app.add_subcommand("sheet", "A labelled PNG of the scene per shading mode, per term, or its error");
  sheet->add_option("scene", sheet_cmd.scene, "Scene file (JSON)")->required();
  sheet->add_option("-o,--output", sheet_cmd.output, "Output .png or .jpg")->required();
  sheet->add_option("--modes", sheet_modes, "Comma-separated shading modes (default none,flat,gouraud,phong; flat,gouraud,phong with --error)");
  auto* terms_flag = sheet->add_flag("--terms", sheet_terms, "Panels ambient | diffuse | specular | final for the scene's mode");
  sheet->add_flag("--error", sheet_error, "Per mode, the difference against Phong at 4x4 supersampling, false-coloured")->excludes(terms_flag);
  sheet->add_option("--width", sheet_cmd.width, "Panel width (keeps the aspect ratio)")->check(CLI::Range(16, 8192));
  sheet->add_option("--threads", sheet_cmd.threads, "Worker threads (0 = all cores)")->check(CLI::Range(0, 4096));

  ValidateCommand val_cmd;
  std::string val_modes;
  auto* validate = app.add_subcommand(
      "validate", "Compare the ray caster with an OpenGL rasterizer, or with your renderer's image (--image), pixel by pixel");
  validate->add_option("scene", val_cmd.scene, "Scene file (JSON)")->required();
  validate->add_option("--image", val_cmd.image,
                       "Judge this image of the scene (linear EXR, or 8/16-bit sRGB PNG, JPEG or TIFF) instead of OpenGL's");
  validate->add_option("--json", val_cmd.json, "With --image: write the whole report, with the tolerances, as JSON");
  validate->add_option("--mode", val_modes,
                       "Comma-separated: none, flat, gouraud, phong, fixed (Mesa's fixed function), or all (default); "
                       "with --image one mode, default the scene's");
  validate->add_option("--diff", val_cmd.diff, "Write a false-colour heat map of |ray - raster| (PNG; one per mode, suffixed)");
  validate->add_option("--max-error", val_cmd.max_error, "Bound on the max abs error over compared pixels (exit 3 above it)")
      ->check(CLI::NonNegativeNumber);
  validate->add_option("--threads", val_cmd.threads, "Ray-caster threads (0 = all cores)")->check(CLI::Range(0, 4096));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11's own codes (105 for a value out of range, 106 for a missing argument, ...)
    // are all one usage error to a script; --help and --version stay 0.
    return app.exit(e) == exit_ok ? exit_ok : exit_usage;
  }

  if (*render) return render_command(r);
  if (*info) return info_cmd;
  if (*mesh) {
    mesh_cmd.normals = !no_normals;
    return mesh_cmd;
  }
  if (*sheet) {
    check_image_path(sheet_cmd.output, "-o");
    if (ends_with_exr(sheet_cmd.output))
      throw InputError(fmt::format("{}: -o: a sheet is a .png or .jpg", sheet_cmd.output));
    SheetOptions& o = sheet_cmd.options;
    o.kind = sheet_terms ? SheetKind::terms : sheet_error ? SheetKind::error : SheetKind::modes;
    if (sheet_error) o.modes = {ShadingMode::flat, ShadingMode::gouraud, ShadingMode::phong};
    if (!sheet_modes.empty()) o.modes = parse_shading_list(sheet_modes, "--modes");
    return sheet_cmd;
  }
  // validate
  if (!std::isfinite(val_cmd.max_error)) throw InputError("--max-error: must be a finite number");
  if (!val_cmd.diff.empty()) check_image_path(val_cmd.diff, "--diff");
  if (!val_cmd.image.empty()) {
    if (!is_readable_image_path(val_cmd.image))
      throw InputError(fmt::format("{}: --image: unknown image format (use .exr, .png, .jpg or .tif)", val_cmd.image));
    if (!val_modes.empty()) {
      const std::vector<ShadingMode> m = parse_shading_list(val_modes, "--mode");
      if (m.size() != 1) throw InputError("--mode: with --image, name one mode (none, flat, gouraud or phong)");
      val_cmd.mode = m[0];
    }
    return val_cmd;
  }
  if (!val_cmd.json.empty()) throw InputError("--json: needs --image (the report of another renderer's image)");
  const ValidateModes modes = parse_validate_modes(val_modes);
  val_cmd.modes = modes.modes;
  val_cmd.fixed_function = modes.fixed_function;
  return val_cmd;
}

}  // namespace shadecast::cli
