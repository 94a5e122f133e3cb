// SPDX-License-Identifier: Apache-2.0
#include "cli/options.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <span>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "shadecast/base/error.h"
#include "cli/command_output.h"
#include "cli/exit_codes.h"
#include "cli/option_checks.h"
#include "cli/render_arguments.h"
#include "cli/usage_errors.h"
#include "io/image_formats.h"

namespace shadecast::cli {
namespace {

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

// The modes an error sheet and a polygons sheet show unless --modes names others (a
// modes sheet: SheetOptions's own).
constexpr ShadingMode error_sheet_modes[] = {ShadingMode::flat, ShadingMode::gouraud, ShadingMode::phong};
constexpr ShadingMode polygons_sheet_modes[] = {ShadingMode::flat, ShadingMode::gouraud};
std::string mode_list(std::span<const ShadingMode> modes) {
  std::vector<std::string> names;
  for (ShadingMode m : modes) names.push_back(to_string(m));
  return fmt::format("{}", fmt::join(names, ","));
}

struct SheetArgs {
  SheetCommand cmd;
  std::string modes;
  bool terms = false, error = false, polygons = false;
};
void add_sheet(CLI::App& app, SheetArgs& s) {
  auto* sheet = app.add_subcommand("sheet", "A labelled PNG of the scene per shading mode, per term, or its error");
  add_scene_argument(*sheet, s.cmd.scene, s.cmd.sets);
  sheet->add_option("-o,--output", s.cmd.output, "Output .png or .jpg")->required();
  sheet->add_option("--modes", s.modes,
                    fmt::format("Comma-separated shading modes (default {}; {} with --error)",
                                mode_list(SheetOptions{}.modes), mode_list(error_sheet_modes)));
  auto* terms_flag = sheet->add_flag("--terms", s.terms, "Panels ambient | diffuse | specular | final for the scene's mode");
  auto* error_flag = sheet->add_flag("--error", s.error, "Per mode, the difference against Phong at 4x4 supersampling, false-coloured")->excludes(terms_flag);
  sheet->add_flag("--polygons", s.polygons,
                  fmt::format("Per mode (default {}), the lecture's polygons beside their triangles",
                              mode_list(polygons_sheet_modes)))
      ->excludes(terms_flag)
      ->excludes(error_flag);
  add_missing_textures(*sheet, s.cmd.missing_textures);
  add_render_option(*sheet, "width", s.cmd.width);  // each panel's
  add_render_option(*sheet, "threads", s.cmd.threads);
}
Command sheet_command(SheetArgs& s) {
  SheetCommand& c = s.cmd;
  c.threads = capped_threads(c.threads, false);
  check_image_path(c.output, "-o");
  if (ends_with_exr(c.output)) throw InputError(fmt::format("{}: -o: a sheet is a .png or .jpg", c.output));
  SheetOptions& o = c.options;
  o.kind = s.terms ? SheetKind::terms : s.error ? SheetKind::error : s.polygons ? SheetKind::polygons : SheetKind::modes;
  if (s.error) o.modes.assign(std::begin(error_sheet_modes), std::end(error_sheet_modes));
  if (s.polygons) o.modes.assign(std::begin(polygons_sheet_modes), std::end(polygons_sheet_modes));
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
  add_scene_argument(*validate, v.cmd.scene, v.cmd.sets);
  validate->add_option("--image", v.cmd.image,
                       "Judge this image of the scene (linear EXR, or 8/16-bit sRGB PNG, JPEG or TIFF) instead of OpenGL's");
  validate->add_option("--json", v.cmd.json,
                       "Write the whole report as JSON (- for standard output, the text then going to standard error)");
  v.mode = validate->add_option("--mode", v.modes,
                                fmt::format("Comma-separated: {}, fixed (Mesa's fixed function), or all (default); "
                                            "with --image one mode, default the scene's",
                                            names_of<ShadingMode>(", ", ", ")))
               ->default_str("all");
  validate->add_option("--diff", v.cmd.diff, "Write a false-colour heat map of |ray - raster| (PNG; one per mode, suffixed)");
  validate->add_option("--max-error", v.cmd.max_error, "Bound on the max abs error over compared pixels (exit 3 above it)")
      ->check(finite_number(false))->capture_default_str();
  add_missing_textures(*validate, v.cmd.missing_textures);
  add_render_option(*validate, "threads", v.cmd.threads);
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
      if (m.size() != 1) throw InputError(fmt::format("--mode: with --image, name one mode ({})", names_of<ShadingMode>()));
      c.mode = m[0];
    }
    return c;
  }
  if (v.mode->count() > 0 && split_list(v.modes).empty())
    throw InputError(fmt::format("--mode \"{}\": names no mode ({}, fixed or all)", v.modes, names_of<ShadingMode>(", ", ", ")));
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
  add_scene_argument(*info, c.scene, c.sets);
  info->add_flag("--json", c.json, "Print it as JSON");
  add_missing_textures(*info, c.missing_textures);
}

void add_scene(CLI::App& app, SceneCommand& c) {
  auto* scene = app.add_subcommand("scene", "Write the scene a bare OBJ renders with (its camera and lights), to edit");
  add_scene_argument(*scene, c.obj, c.sets);
  scene->add_option("-o,--output", c.output, "Output scene file (.json); its mesh path relative to its folder")
      ->required();
}

// An option of a known command given an empty value (`--normals ''`, `--tile=`) is
// refused before CLI11 parses: it took "" as a value and the commands as "not given",
// and each option's own check would call it a bad value instead.
void refuse_empty_values(CLI::App& app, int argc, char** argv) {
  const std::vector<std::string> commands = subcommand_names(app);
  if (argc < 2 || std::find(commands.begin(), commands.end(), argv[1]) == commands.end()) return;
  const CLI::App* sub = app.get_subcommand(argv[1]);
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") return;
    const size_t eq = arg.find('=');
    const bool empty = eq != std::string::npos ? eq + 1 == arg.size() : i + 1 < argc && argv[i + 1][0] == '\0';
    const CLI::Option* o = arg.starts_with("-") && empty ? sub->get_option_no_throw(arg.substr(0, eq)) : nullptr;
    if (o && o->get_type_size() != 0)
      throw CLI::ValidationError(arg.substr(0, eq), "an empty value (give one, or leave the option out)");
  }
}

// The options given to `sub`, by long name, with their text.
std::vector<GivenOption> given_options(const CLI::App& sub) {
  std::vector<GivenOption> out;
  for (const CLI::Option* o : sub.get_options())
    if (o->count() > 0 && o->nonpositional() && !o->get_lnames().empty())
      out.push_back({o->get_lnames()[0], fmt::format("{}", fmt::join(o->results(), ","))});
  return out;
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
  SceneCommand scene;
  add_render(app, render);
  add_info(app, info);
  add_mesh(app, mesh);
  add_sheet(app, sheet);
  add_validate(app, validate);
  add_assemble(app, assemble);
  add_scene(app, scene);
  // `shadecast help [COMMAND]`, as git and cargo take it: that command's --help.
  std::vector<char*> args(argv, argv + argc);
  static char help_flag[] = "--help";
  if (argc >= 2 && argc <= 3 && std::string_view(argv[1]) == "help") {
    args.erase(args.begin() + 1);
    args.push_back(help_flag);
  }
  argc = int(args.size());
  argv = args.data();
  std::vector<GivenOption> given;
  try {
    refuse_empty_values(app, argc, argv);
    app.parse(argc, argv);
    given = given_options(*app.get_subcommands()[0]);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == int(CLI::ExitCodes::Success)) return flushed_stdout(app.exit(e));  // --help, --version: 0, once written
    // CLI11's own codes (105 for a value out of range, 106 for a missing argument, ...)
    // are all one usage error to a script, said as every other error is.
    const std::vector<std::string> commands = subcommand_names(app);
    const bool known = argc > 1 && std::find(commands.begin(), commands.end(), argv[1]) != commands.end();
    fmt::print(stderr, "shadecast: error: {}\nRun 'shadecast{} --help' for the options.\n",
               usage_error(app, e, argc, argv), known ? std::string(" ") + argv[1] : "");
    return exit_usage;
  }
  const std::string chosen = app.get_subcommands()[0]->get_name();
  render.cmd.given = std::move(given);
  if (chosen == "render") return render_command(render);
  if (chosen == "info") return info;
  if (chosen == "mesh") return mesh_command(mesh);
  if (chosen == "sheet") return sheet_command(sheet);
  if (chosen == "assemble") return assemble_command(assemble);
  if (chosen == "scene") return scene;
  return validate_command(validate);
}

}  // namespace shadecast::cli
