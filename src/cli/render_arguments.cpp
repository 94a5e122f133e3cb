// SPDX-License-Identifier: Apache-2.0
#include "cli/render_arguments.h"

#include <climits>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "shadecast/base/error.h"
#include "cli/option_checks.h"
#include "io/frame_image.h"

namespace shadecast::cli {
namespace {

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

}  // namespace

void add_render(CLI::App& app, RenderArgs& r) {
  auto* render = app.add_subcommand("render", "Render a scene file to EXR (or a PNG/JPG preview)");
  add_scene_argument(*render, r.cmd.scene, r.cmd.sets);
  render->add_option("-o,--output", r.cmd.output, "Output image: .exr (linear float) or .png/.jpg (sRGB preview)")->required();
  render->add_option("--preview", r.cmd.preview, "Also write an sRGB PNG/JPG preview of the same frame");
  for (size_t i = 0; i < render_options().size(); ++i)
    r.setting_option.push_back(add_render_option(*render, render_options()[i].name, r.setting_text[i]));
  render->add_option("--normals", r.normals, normals_option_help())->default_str(from_scene);
  add_missing_textures(*render, r.cmd.missing_textures);
  render->add_option("--exposure", r.cmd.exposure,
                     "Scale the PNG/JPEG preview's linear values by 2^EV before the sRGB curve (the EXR is unchanged)")
      ->type_name("EV")
      ->check(CLI::Validator(
          [](const std::string& text) -> std::string {
            double v = 0;
            if (!CLI::detail::lexical_cast(text, v) || !exposure_in_range(v))
              return fmt::format("{}: must be a number of stops in [-{}, {}]", text, max_exposure_stops,
                                 max_exposure_stops);
            return {};
          },
          ""))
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
  render->add_option("--exr-compression", r.cmd.compression, "Lossless EXR codec: " + described<ExrCompression>())
      ->check(one_of<ExrCompression>())->capture_default_str();
  render->add_option("--bvh", r.bvh, "BVH build: " + described<BvhChoice>())->check(one_of<BvhChoice>())->capture_default_str();
}

namespace {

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

}  // namespace

Command render_command(RenderArgs& a) {
  RenderCommand& c = a.cmd;
  set_render_options(a, c.overrides);
  c.overrides.threads = capped_threads(c.overrides.threads, c.quiet);
  if (!a.normals.empty()) {
    c.normals = parse_normals_rule(a.normals);
    if (!c.normals)
      throw InputError(fmt::format("--normals {}: expected {}", a.normals, normals_rule_expected()));
  }
  if (!a.tile.empty()) c.tile = parse_tile(a.tile);
  set_frames(a, c);
  check_render_images(c);
  c.bvh = *value_named<BvhChoice>(a.bvh);
  return c;
}

}  // namespace shadecast::cli
