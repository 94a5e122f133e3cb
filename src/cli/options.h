// SPDX-License-Identifier: Apache-2.0
// The command line, parsed and checked completely before any work: one value per
// subcommand, every name (modes, AOVs, codecs), number and file extension already
// validated, so a typo is refused before a scene is read. commands.h runs them.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "scene/material.h"
#include "scene/normals_rule.h"
#include "options/render_options.h"
#include "shadecast/scene/render_settings.h"
#include "shadecast/validate/bounds.h"
#include "validate/sheet.h"

namespace shadecast::cli {

// What the command line changes in the scene's own render settings (options/render_options.h).
using shadecast::SettingsOverrides;

// How the BVH is built (trace/accel.h: Embree's low or medium build quality).
enum class BvhChoice { automatic, fast, quality };
inline constexpr NamedValue<BvhChoice> bvh_choice_names[] = {
    {BvhChoice::automatic, "auto", "the cheaper over the rays of this process's frames: quality from 100 primary rays a primitive, else fast"},
    {BvhChoice::fast, "fast", "a quicker build, slower rays"},
    {BvhChoice::quality, "quality", "a slower build, faster rays"},
};
constexpr ValueTable<BvhChoice> value_table(BvhChoice) { return {"build", bvh_choice_names}; }

// An option as given on the command line: its long name without "--" and its text
// (a repeated option's values joined by commas), for the messages that name it.
struct GivenOption {
  std::string name, text;
};

// --frames A:B[:S]: frames A, A + S, ... up to B (inclusive) of a camera sequence.
struct FrameRange {
  int first = 0, last = 0, step = 1;
};

struct RenderCommand {
  std::string scene, output, preview;
  std::vector<std::string> sets;  // --set KEY=VALUE (scene/scene_overrides.h)
  SettingsOverrides overrides;  // the render options (options/render_options.h), AOVs and kernel among them
  std::optional<std::pair<int, int>> tile;  // i of n
  std::string cameras;                      // a camera sequence, or empty
  std::optional<int> frame;
  std::optional<FrameRange> frames;
  std::string compression;
  BvhChoice bvh = BvhChoice::automatic;
  bool quiet = false, stats = false;
  // A frame (or band) whose outputs exist and whose EXR records the provenance it
  // would be made with now is not rendered again (io/provenance.h).
  bool skip_existing = false;
  std::string stats_json;  // --stats-json FILE: the stats as JSON (machine_output.h)
  std::optional<NormalsRule> normals;  // --normals: replaces the scene's `normals` rule
  MissingTextures missing_textures = MissingTextures::error;  // --missing-textures error|warn
  double exposure = 0;  // --exposure EV: the PNG/JPEG previews' values times 2^EV
  std::vector<GivenOption> given;  // every option given, for the unused ones' warnings (unused_options.h)
};

// shadecast assemble: the whole frame from its bands (io/band_assembly.h).
struct AssembleCommand {
  std::vector<std::string> parts;
  std::string output;
  std::optional<std::string> compression;  // unset: the bands' own
  bool quiet = false;
};

struct InfoCommand {
  std::string scene;
  std::vector<std::string> sets;
  MissingTextures missing_textures = MissingTextures::error;
  bool json = false;  // --json
};

struct SheetCommand {
  std::string scene, output;
  std::vector<std::string> sets;
  MissingTextures missing_textures = MissingTextures::error;
  SheetOptions options;
  std::optional<int> width;  // panel width, keeping the aspect ratio
  int threads = 0;
};

struct ValidateCommand {
  std::string scene, diff;
  std::vector<std::string> sets;
  MissingTextures missing_textures = MissingTextures::error;
  // --image: judge this file (another renderer's image) instead of rendering OpenGL's;
  // then `mode` is the one mode checked (unset: the scene's own) and --json may be given.
  std::string image, json;
  std::optional<ShadingMode> mode;
  std::vector<ShadingMode> modes;
  bool fixed_function = true;
  double max_error = default_max_error;
  int threads = 0;
};

// shadecast scene: a bare OBJ's scene (scene/obj_scene.h), written for editing.
struct SceneCommand {
  std::string obj, output;
  std::vector<std::string> sets;
};

struct MeshCommand {
  std::string shape, output;
  size_t triangles = 1000;
  float radius = 1, minor_radius = 0.35f;
  bool normals = true;
};

using Command =
    std::variant<RenderCommand, InfoCommand, SheetCommand, ValidateCommand, MeshCommand, AssembleCommand, SceneCommand>;

// Parses argv. Returns the command, or the exit code when the command line has been
// answered (--help, --version) or refused (the message is printed, naming the option).
std::variant<Command, int> parse_command_line(int argc, char** argv);


}  // namespace shadecast::cli
