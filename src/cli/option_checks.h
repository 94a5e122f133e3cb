// SPDX-License-Identifier: Apache-2.0
// The checks every subcommand's options share, as CLI11 validators and helpers: integers
// through the options' one parser, finite numbers, image extensions, the thread cap,
// and an option registered from the render options' table (options/render_options.h)
// with its name, help, range and message, so `sheet` and `validate` take --threads and
// --width as `render` does.
#pragma once

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "options/render_options.h"
#include "scene/scene_overrides.h"

namespace shadecast::cli {

// Defaults are shown in --help: the value itself, or where it comes from.
inline constexpr const char* scene_help =
    "Scene file (JSON), or a bare OBJ (its camera and lights by docs/scene-format.md's rule); - reads a scene from "
    "standard input (mesh paths then relative to the working folder)";
inline constexpr const char* from_scene = "the scene's";

// parse_integer_option (options/render_options.h) as a CLI11 check: runs on the text before CLI11 converts it.
CLI::Validator integer_in(long long lo, long long hi);
// A finite number, for options CLI11 would otherwise let NaN through (NaN > 0 is false,
// but so is NaN <= 0, which is what CLI11's PositiveNumber tests).
CLI::Validator finite_number(bool positive, double most = HUGE_VAL);
// A render option's own check and message as a CLI11 check, for the options whose bad
// value is a usage error (RenderOption::usage_error); the message without the option's
// name, which CLI11 puts first.
CLI::Validator render_option_check(const RenderOption& option);
// The row of render_options() called `name`.
const RenderOption& render_option(std::string_view name);
// Registers render option `name` on `sub` into `value` as `render` does (help, value
// form, check, default), `help` replacing the table's where the subcommand means
// something else by it (sheet's --width is a panel's).
template <class T>
CLI::Option* add_render_option(CLI::App& sub, std::string_view name, T& value, const std::string& help = {}) {
  const RenderOption& o = render_option(name);
  CLI::Option* option = sub.add_option(std::string("--") + o.name, value, help.empty() ? o.help : help);
  option->type_name(o.value_form);
  if (o.usage_error) option->check(render_option_check(o));
  if (*o.default_text) option->default_str(o.default_text);
  return option;
}

// CLI11's check that a value is one of E's names (shadecast/base/named_values.h), with
// the tables' one message and its did-you-mean (unknown_name); --help shows them as ":{a,b}".
template <class E>
CLI::Validator one_of() {
  return CLI::Validator(
      [](const std::string& text) -> std::string { return value_named<E>(text) ? "" : unknown_name<E>(text); },
      "{" + names_of<E>(",", ",") + "}");
}

// TBB runs at most one thread per CPU this process may use (its affinity mask) and
// prints its own warning beyond; asking for more is capped here, with a warning.
int capped_threads(int threads, bool quiet);
void warn(bool quiet, const std::string& what);
// The scene argument and its --set KEY=VALUE overrides (scene/scene_overrides.h), alike
// for every subcommand that reads a scene; each --set's form is checked as a usage error.
void add_scene_argument(CLI::App& sub, std::string& scene, std::vector<std::string>& sets);
// The --set texts as overrides (their form already checked).
std::vector<SceneOverride> scene_overrides(const std::vector<std::string>& sets);
void check_image_path(const std::string& path, const char* option);
// --missing-textures, for every command that loads a scene's maps (render, info, sheet,
// validate): the loader's refusal of a missing map suggests it, so each takes it.
CLI::Option* add_missing_textures(CLI::App& sub, MissingTextures& value);

}  // namespace shadecast::cli
