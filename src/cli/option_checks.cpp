// SPDX-License-Identifier: Apache-2.0
#include "cli/option_checks.h"

#include <cstdio>

#include <sched.h>

#include <fmt/format.h>

#include "shadecast/base/error.h"
#include "io/image_formats.h"

namespace shadecast::cli {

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

CLI::Validator finite_number(bool positive, double most) {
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

const RenderOption& render_option(std::string_view name) {
  for (const RenderOption& o : render_options())
    if (name == o.name) return o;
  throw std::logic_error(fmt::format("no render option --{}", name));
}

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

void warn(bool quiet, const std::string& what) {
  if (!quiet) std::fprintf(stderr, "shadecast: warning: %s\n", what.c_str());
}

void check_image_path(const std::string& path, const char* option) {
  if (!is_supported_image_path(path))
    throw InputError(fmt::format("{}: {}: unknown image format (use .exr, .png or .jpg)", path, option));
}

void add_scene_argument(CLI::App& sub, std::string& scene, std::vector<std::string>& sets) {
  sub.add_option("scene", scene, scene_help)->required();
  sub.add_option("--set", sets,
                 "Set a scene key before the scene is read, as the file would: KEY=VALUE, VALUE JSON or a word "
                 "(camera.fov_y=30, lights[0].color=[1,0,0], shading=flat); repeatable")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE")
      ->check(CLI::Validator(
          [](std::string& text) {
            try {
              parse_override(text);
              return std::string();
            } catch (const InputError& e) {
              const std::string what = e.what();
              return what.substr(what.find(": ") + 2);  // CLI11 names the option and the value itself
            }
          },
          "", ""));
}

CLI::Option* add_missing_textures(CLI::App& sub, MissingTextures& value) {
  return sub
      .add_option_function<std::string>(
          "--missing-textures", [&value](const std::string& name) { value = *value_named<MissingTextures>(name); },
          missing_textures_help())
      ->check(one_of<MissingTextures>())
      ->default_str(name_of(MissingTextures::error));
}

std::vector<SceneOverride> scene_overrides(const std::vector<std::string>& sets) {
  std::vector<SceneOverride> out;
  for (const std::string& s : sets) out.push_back(parse_override(s));
  return out;
}

}  // namespace shadecast::cli
