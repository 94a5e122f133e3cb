#include "cli/options.h"

#include <algorithm>
#include <climits>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include <sched.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "shadecast/base/error.h"
#include "cli/exit_codes.h"
#include "io/image_formats.h"

namespace shadecast::cli {
namespace {

// parse_integer_option (options/render_options.h) as a CLI11 check: runs on the text before CLI11 converts it.
CLI::Validator integer_in(long long lo, long long hi) {
  return CLI::Validator(
      [lo, hi](const std::string& text) -> std::string {
        try {
          parse_integer_option(text, "", lo, hi);
          return {};
        } catch (const InputError& e) {
          return std::string(e.what()).substr(1);  // without the empty option's space
        }
      },
      fmt::format("INT in [{} - {}]", lo, hi));
}

// A finite number, for options CLI11 would otherwise let NaN through (NaN > 0 is false,
// but so is NaN <= 0, which is what CLI11's PositiveNumber tests).
CLI::Validator finite_number(bool positive, double most = HUGE_VAL) {
  return CLI::Validator(
      [positive, most](const std::string& text) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v) || (positive ? !(v > 0) : !(v >= 0)))
          return fmt::format("{}: must be a finite number {} 0", text, positive ? ">" : ">=");
        if (v > most) return fmt::format("{}: must be at most {:g}", text, most);
        return {};
      },
      positive ? "POSITIVE" : "NONNEGATIVE");
}

// TBB runs at most one thread per CPU this process may use (its affinity mask) and
// prints its own warning beyond; asking for more is capped here, with a warning.
int capped_threads(int threads, bool quiet) {
  cpu_set_t set;
  CPU_ZERO(&set);
  const int cpus = ::sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) : 0;
  if (cpus <= 0 || threads <= cpus) return threads;
  if (!quiet)
    std::fprintf(stderr, "shadecast: warning: --threads %d: this process may use %d CPUs; using %d threads\n", threads,
                 cpus, cpus);
  return cpus;
}

// Optimal string alignment distance (Damerau-Levenshtein without repeated edits): a
// typo's swapped pair of letters counts once, as a reader sees it ("--widht").
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i)
    for (size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1])});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

void warn(bool quiet, const std::string& what) {
  if (!quiet) std::fprintf(stderr, "shadecast: warning: %s\n", what.c_str());
}

void check_image_path(const std::string& path, const char* option) {
  if (!is_supported_image_path(path))
    throw InputError(fmt::format("{}: {}: unknown image format (use .exr, .png or .jpg)", path, option));
}

// "--tile i/n": part i (0-based) of n bands of rows. That n is at most the image
// height is checked once the scene is loaded.
std::pair<int, int> parse_tile(const std::string& text) {
  const size_t slash = text.find('/');
  if (slash == std::string::npos)
    throw InputError(fmt::format("--tile {}: expected i/n, part i of n bands (0 <= i < n)", text));
  const long long n = parse_integer_option(text.substr(slash + 1), fmt::format("--tile {}: n =", text), 1, max_image_side);
  const long long i = parse_integer_option(text.substr(0, slash), fmt::format("--tile {}: i =", text), 0, n - 1);
  return {int(i), int(n)};
}

// "--frames A:B[:S]": non-negative integers, nothing else, A <= B, S >= 1. That B is
// inside the camera sequence is checked once it is read.
FrameRange parse_frames(const std::string& text) {
  const std::string usage =
      fmt::format("--frames {}: expected A:B or A:B:S, frames A to B (inclusive) every S frames", text);
  std::vector<int> numbers;
  for (size_t begin = 0; begin <= text.size(); begin = std::min(text.find(':', begin), text.size()) + 1) {
    const std::string number = text.substr(begin, text.find(':', begin) - begin);
    if (number.starts_with('-')) throw InputError(usage);  // frame numbers have no sign, not even -0
    try {
      numbers.push_back(int(parse_integer_option(number, "", 0, INT_MAX)));
    } catch (const InputError& e) {
      throw InputError(fmt::format("{} ({})", usage, std::string_view(e.what()).substr(1)));  // without the empty name's space
    }
  }
  if (numbers.size() < 2 || numbers.size() > 3) throw InputError(usage);
  const FrameRange r{numbers[0], numbers[1], numbers.size() == 3 ? numbers[2] : 1};
  if (r.first > r.last) throw InputError(fmt::format("--frames {}: the first frame is after the last", text));
  if (r.step < 1) throw InputError(fmt::format("--frames {}: the step must be at least 1", text));
  return r;
}

void check_frame_pattern(const std::string& path, const char* option) {
  if (path.find('#') == std::string::npos)
    throw InputError(fmt::format("{}: {}: with --cameras the name needs a run of '#' for the frame number", path, option));
}

// Defaults are shown in --help: the value itself, or where it comes from.
constexpr const char* scene_help =
    "Scene file (JSON); - reads it from standard input (mesh paths then relative to the working folder)";
constexpr const char* from_scene = "the scene's";

// A render option's own check and message (options/render_options.h) as a CLI11 check,
// for the options whose bad value is a usage error (RenderOption::usage_error); the
// message without the option's name, which CLI11 puts first.
CLI::Validator render_option_check(const RenderOption& option) {
  return CLI::Validator(
      [&option](const std::string& text) -> std::string {
        try {
          SettingsOverrides scratch;
          option.set(scratch, text);
          return {};
        } catch (const InputError& e) {
          // "--width 0: must be ..." and "--kernel: fast not in ..." lose "--width " and "--kernel: ".
          std::string_view what = e.what();
          const std::string name = std::string("--") + option.name;
          if (what.starts_with(name)) what.remove_prefix(name.size());
          if (what.starts_with(": ")) what.remove_prefix(2);
          else if (what.starts_with(" ")) what.remove_prefix(1);
          return std::string(what);
        }
      },
      "");  // --help shows the value's form as the option's type
}

// The values CLI11 collects for `render`, before they are checked into a RenderCommand.
struct RenderArgs {
  RenderArgs() { cmd.compression = default_exr_compression; }
  RenderCommand cmd;  // the options CLI11 stores as they are (files, flags, --frame, --cameras, the codec)
  std::string tile, bvh = "auto", normals, missing_textures = "error", frames;
  // The render options of options/render_options.h, in its table's order: each one's
  // text and its CLI11 option (count() > 0: given).
  std::vector<std::string> setting_text = std::vector<std::string>(render_options().size());
  std::vector<CLI::Option*> setting_option;
  // The text of render option `name` as given, or empty.
  std::string given(std::string_view name) const {
    for (size_t i = 0; i < setting_option.size(); ++i)
      if (render_options()[i].name == name && setting_option[i]->count() > 0) return setting_text[i];
    return {};
  }
};

void add_render(CLI::App& app, RenderArgs& r) {
  auto* render = app.add_subcommand("render", "Render a scene file to EXR (or a PNG/JPG preview)");
  render->add_option("scene", r.cmd.scene, scene_help)->required();
  render->add_option("-o,--output", r.cmd.output, "Output image: .exr (linear float) or .png/.jpg (sRGB preview)")->required();
  render->add_option("--preview", r.cmd.preview, "Also write an sRGB PNG/JPG preview of the same frame");
  for (size_t i = 0; i < render_options().size(); ++i) {
    const RenderOption& o = render_options()[i];
    CLI::Option* option = render->add_option(std::string("--") + o.name, r.setting_text[i], o.help);
    option->type_name(o.value_form);
    if (o.usage_error) option->check(render_option_check(o));
    if (*o.default_text) option->default_str(o.default_text);
    r.setting_option.push_back(option);
  }
  render->add_option("--normals", r.normals,
                     "Override where vertex normals average (no vn): obj (smoothing groups), all, faces, or a crease angle")
      ->default_str(from_scene);
  render->add_option("--missing-textures", r.missing_textures,
                     "A texture file that cannot be read: error (default), or warn (the material's constant)")
      ->check(CLI::IsMember({"error", "warn"}))
      ->capture_default_str();
  render->add_flag("--quiet", r.cmd.quiet, "No progress bar, warnings or summary");
  render->add_flag("--stats", r.cmd.stats, "Print the feature set, the kernel used and the time of each stage");
  render->add_option("--stats-json", r.cmd.stats_json,
                     "Write the feature set, the kernel and each stage's time and peak memory as JSON (- for standard output)");
  render->add_option("--tile", r.tile, "Render part i of n (i/n, from 0): a band of rows, written as an EXR data window");
  render->add_option("--cameras", r.cmd.cameras, "A camera sequence (JSON array of cameras): one frame each, one BVH; -o needs '#'s");
  auto* frame_option =
      render->add_option("--frame", r.cmd.frame, "With --cameras: render only this frame (from 0)")->check(integer_in(0, 1 << 30));
  render->add_option("--frames", r.frames, "With --cameras: render frames A to B (inclusive) every S: A:B or A:B:S")
      ->excludes(frame_option);
  render->add_flag("--skip-existing", r.cmd.skip_existing,
                   "Do not render a frame or band again whose EXR exists and records the same provenance");
  render->add_option("--exr-compression", r.cmd.compression, "Lossless EXR codec: none (the fastest), rle, zips, zip, piz")
      ->check(CLI::IsMember(exr_compressions()))->capture_default_str();
  render->add_option("--bvh", r.bvh, "BVH build: auto (fast when this process renders one frame, else quality), fast, quality")
      ->check(CLI::IsMember({"auto", "fast", "quality"}))->capture_default_str();
}

// The render options given, set as the library sets them by name: a bad name is bad
// input here (exit 1); the usage errors' checks already ran in the parse.
void set_render_options(const RenderArgs& a, SettingsOverrides& o) {
  for (size_t i = 0; i < a.setting_option.size(); ++i)
    if (a.setting_option[i]->count() > 0) set_render_option(o, render_options()[i].name, a.setting_text[i]);
}

// The output images: known formats, and not one file twice (the second would replace the first).
void check_render_images(const RenderCommand& c) {
  check_image_path(c.output, "-o");
  if (!c.preview.empty()) check_image_path(c.preview, "--preview");
  if (!c.preview.empty() && std::filesystem::absolute(c.preview).lexically_normal() ==
                                std::filesystem::absolute(c.output).lexically_normal())
    throw InputError(fmt::format("{}: --preview: is the -o image itself", c.preview));
  if (c.skip_existing && !ends_with_exr(c.output))
    throw InputError(fmt::format("{}: -o: --skip-existing needs an EXR (only EXR files record their provenance)",
                                 c.output));
  if (!c.cameras.empty()) {
    check_frame_pattern(c.output, "-o");
    if (!c.preview.empty()) check_frame_pattern(c.preview, "--preview");
  }
}

// A camera sequence's --frame / --frames, which need --cameras.
void set_frames(const RenderArgs& a, RenderCommand& c) {
  if (c.frame && c.cameras.empty()) throw InputError("--frame: needs --cameras (a camera sequence)");
  if (!a.frames.empty()) {
    c.frames = parse_frames(a.frames);
    if (c.cameras.empty()) throw InputError("--frames: needs --cameras (a camera sequence)");
  }
}

Command render_command(RenderArgs& a) {
  RenderCommand& c = a.cmd;
  set_render_options(a, c.overrides);
  c.overrides.threads = capped_threads(c.overrides.threads, c.quiet);
  if (!a.normals.empty()) {
    c.normals = parse_normals_rule(a.normals);
    if (!c.normals)
      throw InputError(fmt::format("--normals {}: expected obj, all, faces or a crease angle in degrees, in (0, 180)",
                                   a.normals));
  }
  c.missing_textures = a.missing_textures == "warn" ? MissingTextures::warn : MissingTextures::error;
  if (!a.tile.empty()) c.tile = parse_tile(a.tile);
  set_frames(a, c);
  check_render_images(c);
  // Accepted, and not used: said, naming the option.
  if (!ends_with_exr(c.output)) {
    if (!a.given("aov").empty())
      warn(c.quiet, fmt::format("--aov {}: {} is an RGB preview; the AOVs go only into an EXR (give -o x.exr)",
                                a.given("aov"), c.output));
    if (c.tile)
      warn(c.quiet, fmt::format("--tile {}: {} is a preview without a data window: it holds the band's rows, but "
                                "not where they go (give -o x.exr to assemble the parts)", a.tile, c.output));
  }
  c.bvh = a.bvh == "fast" ? BvhChoice::fast : a.bvh == "quality" ? BvhChoice::quality : BvhChoice::automatic;
  return c;
}

}  // namespace

std::string closest_name(const std::string& typed, const std::vector<std::string>& names) {
  std::string best;
  size_t best_distance = std::max<size_t>(2, typed.size() / 3) + 1;  // beyond that a guess misleads
  for (const std::string& n : names) {
    const size_t d = edit_distance(typed, n);
    if (d < best_distance) best = n, best_distance = d;
  }
  return best;
}

std::string frame_path(const std::string& pattern, int frame) {
  const size_t a = pattern.find('#'), b = pattern.find_first_not_of('#', a);
  const size_t width = (b == std::string::npos ? pattern.size() : b) - a;
  return pattern.substr(0, a) + fmt::format("{:0{}}", frame, width) + (b == std::string::npos ? "" : pattern.substr(b));
}

namespace {

std::vector<std::string> subcommand_names(const CLI::App& app) {
  std::vector<std::string> out;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) out.push_back(sub->get_name());
  return out;
}

std::vector<std::string> option_names(const CLI::App& sub) {
  std::vector<std::string> out;
  for (const CLI::Option* o : sub.get_options()) {
    for (const std::string& n : o->get_lnames()) out.push_back("--" + n);
    for (const std::string& n : o->get_snames()) out.push_back("-" + n);
  }
  return out;
}

std::string did_you_mean(const std::string& typed, const std::vector<std::string>& names) {
  const std::string best = closest_name(typed, names);
  return best.empty() ? "" : fmt::format(" (did you mean {}?)", best);
}

// CLI11's error in shadecast's one style, with what the user most likely meant: an
// unknown command or option is named with its nearest spelling.
std::string usage_error(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  const std::vector<std::string> commands = subcommand_names(app);
  const std::string listed = fmt::format("the commands are {}", fmt::join(commands, ", "));
  if (argc < 2) return fmt::format("no command given; {}", listed);
  const std::string first = argv[1];
  if (first[0] != '-' && std::find(commands.begin(), commands.end(), first) == commands.end())
    return fmt::format("unknown command \"{}\"{}; {}", first, did_you_mean(first, commands), listed);
  if (first[0] == '-') return fmt::format("{}; {}", e.what(), listed);
  const CLI::App& sub = *app.get_subcommand(first);
  const std::vector<std::string> known = option_names(sub);
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;
    if (arg.size() < 2 || arg[0] != '-' || (arg[1] != '-' && std::isdigit(static_cast<unsigned char>(arg[1])))) continue;
    const std::string name = arg.substr(0, arg.find('='));
    if (name == "-h" || name == "--help" || std::find(known.begin(), known.end(), name) != known.end()) continue;
    return fmt::format("{}: unknown option {}{}", first, name, did_you_mean(name, known));
  }
  return fmt::format("{}: {}", first, e.what());
}

// The other subcommands: each registers its options (add_*) and checks what was given
// into its Command (*_command).
struct MeshArgs {
  MeshCommand cmd;
  bool no_normals = false;
  CLI::Option* minor_radius = nullptr;
};
void add_mesh(CLI::App& app, MeshArgs& m) {
  auto* mesh = app.add_subcommand("mesh", "Generate a test mesh as OBJ");
  mesh->add_option("shape", m.cmd.shape, "sphere, torus or plane")->required()->check(CLI::IsMember({"sphere", "torus", "plane"}));
  mesh->add_option("-n,--triangles", m.cmd.triangles, "At least this many triangles")
      ->check(integer_in(1, 1 << 28))->capture_default_str();
  // At most 1e36: the written coordinates (a torus's R + r) stay inside the 1e37 the OBJ
  // reader takes; 1e39 overflowed float and wrote `v -nan inf -nan`.
  mesh->add_option("--radius", m.cmd.radius, "Sphere radius, torus major radius, plane half-size")
      ->check(finite_number(true, 1e36))->capture_default_str();
  m.minor_radius = mesh->add_option("--minor-radius", m.cmd.minor_radius, "Torus tube radius (at most --radius)")
                       ->check(finite_number(true, 1e36))->capture_default_str();
  mesh->add_flag("--no-normals", m.no_normals, "Write no vn lines (the loader then averages normals)");
  mesh->add_option("-o,--output", m.cmd.output, "Output .obj")->required();
}
Command mesh_command(MeshArgs& m) {
  MeshCommand& c = m.cmd;
  c.normals = !m.no_normals;
  if (m.minor_radius->count() > 0 && c.shape != "torus")
    warn(false, fmt::format("--minor-radius {}: a {} has no tube; only a torus uses it", c.minor_radius, c.shape));
  // Beyond its major radius a torus's tube passes through the axis and the surface
  // intersects itself (a spindle torus): inside-out triangles, not a torus.
  if (c.shape == "torus" && c.minor_radius > c.radius)
    throw InputError(fmt::format("--minor-radius {}: exceeds the torus's major radius (--radius {}); the surface "
                                 "would pass through itself",
                                 c.minor_radius, c.radius));
  return c;
}

struct SheetArgs {
  SheetCommand cmd;
  std::string modes;
  bool terms = false, error = false, polygons = false;
};
void add_sheet(CLI::App& app, SheetArgs& s) {
  auto* sheet = app.add_subcommand("sheet", "A labelled PNG of the scene per shading mode, per term, or its error");
  sheet->add_option("scene", s.cmd.scene, scene_help)->required();
  sheet->add_option("-o,--output", s.cmd.output, "Output .png or .jpg")->required();
  sheet->add_option("--modes", s.modes, "Comma-separated shading modes (default none,flat,gouraud,phong; flat,gouraud,phong with --error)");
  auto* terms_flag = sheet->add_flag("--terms", s.terms, "Panels ambient | diffuse | specular | final for the scene's mode");
  auto* error_flag = sheet->add_flag("--error", s.error, "Per mode, the difference against Phong at 4x4 supersampling, false-coloured")->excludes(terms_flag);
  sheet->add_flag("--polygons", s.polygons, "Per mode (default flat,gouraud), the lecture's polygons beside their triangles")
      ->excludes(terms_flag)
      ->excludes(error_flag);
  sheet->add_option("--width", s.cmd.width, "Panel width (keeps the aspect ratio)")->check(integer_in(16, 8192))
      ->default_str(from_scene);
  sheet->add_option("--threads", s.cmd.threads, "Worker threads (0 = all cores)")->check(integer_in(0, max_threads))
      ->capture_default_str();
}
Command sheet_command(SheetArgs& s) {
  SheetCommand& c = s.cmd;
  c.threads = capped_threads(c.threads, false);
  check_image_path(c.output, "-o");
  if (ends_with_exr(c.output)) throw InputError(fmt::format("{}: -o: a sheet is a .png or .jpg", c.output));
  SheetOptions& o = c.options;
  o.kind = s.terms ? SheetKind::terms : s.error ? SheetKind::error : s.polygons ? SheetKind::polygons : SheetKind::modes;
  if (s.error) o.modes = {ShadingMode::flat, ShadingMode::gouraud, ShadingMode::phong};
  if (s.polygons) o.modes = {ShadingMode::flat, ShadingMode::gouraud};
  if (!s.modes.empty()) o.modes = parse_shading_list(s.modes, "--modes");
  return c;
}

struct ValidateArgs {
  ValidateCommand cmd;
  std::string modes;
  CLI::Option* mode = nullptr;
};
void add_validate(CLI::App& app, ValidateArgs& v) {
  auto* validate = app.add_subcommand(
      "validate", "Compare the ray caster with an OpenGL rasterizer, or with your renderer's image (--image), pixel by pixel");
  validate->add_option("scene", v.cmd.scene, scene_help)->required();
  validate->add_option("--image", v.cmd.image,
                       "Judge this image of the scene (linear EXR, or 8/16-bit sRGB PNG, JPEG or TIFF) instead of OpenGL's");
  validate->add_option("--json", v.cmd.json,
                       "Write the whole report as JSON (- for standard output, the text then going to standard error)");
  v.mode = validate->add_option("--mode", v.modes,
                                "Comma-separated: none, flat, gouraud, phong, fixed (Mesa's fixed function), or all "
                                "(default); with --image one mode, default the scene's")
               ->default_str("all");
  validate->add_option("--diff", v.cmd.diff, "Write a false-colour heat map of |ray - raster| (PNG; one per mode, suffixed)");
  validate->add_option("--max-error", v.cmd.max_error, "Bound on the max abs error over compared pixels (exit 3 above it)")
      ->check(finite_number(false))->capture_default_str();
  validate->add_option("--threads", v.cmd.threads, "Ray-caster threads (0 = all cores)")->check(integer_in(0, max_threads))
      ->capture_default_str();
}
Command validate_command(ValidateArgs& v) {
  ValidateCommand& c = v.cmd;
  c.threads = capped_threads(c.threads, false);
  if (!std::isfinite(c.max_error)) throw InputError("--max-error: must be a finite number");
  if (!c.diff.empty()) check_image_path(c.diff, "--diff");
  if (!c.image.empty()) {
    if (!is_readable_image_path(c.image))
      throw InputError(fmt::format("{}: --image: unknown image format (use .exr, .png, .jpg or .tif)", c.image));
    if (v.mode->count() > 0) {
      const std::vector<ShadingMode> m = parse_shading_list(v.modes, "--mode");
      if (m.size() != 1) throw InputError("--mode: with --image, name one mode (none, flat, gouraud or phong)");
      c.mode = m[0];
    }
    return c;
  }
  if (v.mode->count() > 0 && split_list(v.modes).empty())
    throw InputError(fmt::format("--mode \"{}\": names no mode (none, flat, gouraud, phong, fixed or all)", v.modes));
  const ValidateModes modes = parse_validate_modes(v.modes);
  c.modes = modes.modes;
  c.fixed_function = modes.fixed_function;
  return c;
}

struct AssembleArgs {
  AssembleCommand cmd;
  std::string compression;
};
void add_assemble(CLI::App& app, AssembleArgs& a) {
  auto* assemble = app.add_subcommand(
      "assemble", "Compose the whole frame from its bands (render --tile i/n), refusing bands of another render");
  assemble->add_option("parts", a.cmd.parts, "The bands' EXR files, in any order")->required();
  assemble->add_option("-o,--output", a.cmd.output, "The whole frame (.exr)")->required();
  assemble->add_option("--exr-compression", a.compression, "Lossless EXR codec (default: the bands')")
      ->check(CLI::IsMember(exr_compressions()));
  assemble->add_flag("--quiet", a.cmd.quiet, "No summary");
}
Command assemble_command(AssembleArgs& a) {
  if (!ends_with_exr(a.cmd.output))
    throw InputError(fmt::format("{}: -o: the assembled frame is an EXR", a.cmd.output));
  if (!a.compression.empty()) a.cmd.compression = a.compression;
  return a.cmd;
}

void add_info(CLI::App& app, InfoCommand& c) {
  auto* info = app.add_subcommand("info", "Describe a scene: counts and what it uses");
  info->add_option("scene", c.scene, scene_help)->required();
  info->add_flag("--json", c.json, "Print it as JSON");
}

}  // namespace

std::variant<Command, int> parse_command_line(int argc, char** argv) {
  // Named, so that --help (and the man page made from it) says "shadecast", not argv[0].
  CLI::App app{"shadecast: a ray-cast shader for the classic illumination model", "shadecast"};
  app.set_version_flag("--version", "shadecast " SHADECAST_VERSION);
  app.require_subcommand(1);
  RenderArgs render;
  InfoCommand info;
  MeshArgs mesh;
  SheetArgs sheet;
  ValidateArgs validate;
  AssembleArgs assemble;
  add_render(app, render);
  add_info(app, info);
  add_mesh(app, mesh);
  add_sheet(app, sheet);
  add_validate(app, validate);
  add_assemble(app, assemble);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == int(CLI::ExitCodes::Success)) return app.exit(e);  // --help, --version: 0
    // CLI11's own codes (105 for a value out of range, 106 for a missing argument, ...)
    // are all one usage error to a script, said as every other error is.
    const std::vector<std::string> commands = subcommand_names(app);
    const bool known = argc > 1 && std::find(commands.begin(), commands.end(), argv[1]) != commands.end();
    fmt::print(stderr, "shadecast: error: {}\nRun 'shadecast{} --help' for the options.\n",
               usage_error(app, e, argc, argv), known ? std::string(" ") + argv[1] : "");
    return exit_usage;
  }
  const std::string chosen = app.get_subcommands()[0]->get_name();
  if (chosen == "render") return render_command(render);
  if (chosen == "info") return info;
  if (chosen == "mesh") return mesh_command(mesh);
  if (chosen == "sheet") return sheet_command(sheet);
  if (chosen == "assemble") return assemble_command(assemble);
  return validate_command(validate);
}

}  // namespace shadecast::cli
