// SPDX-License-Identifier: Apache-2.0
// `shadecast render`'s arguments: the options CLI11 collects (RenderArgs), registered
// from the render options' table (options/render_options.h) and the enums' tables, then
// checked into a RenderCommand: the tile, the frame range, the output images.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/options.h"
#include "io/image_formats.h"

namespace shadecast::cli {

// The values CLI11 collects for `render`, before they are checked into a RenderCommand.
struct RenderArgs {
  RenderArgs() { cmd.compression = default_exr_compression; }
  RenderCommand cmd;  // the options CLI11 stores as they are (files, flags, --frame, --cameras, the codec)
  std::string tile, bvh = name_of(BvhChoice::automatic), normals, frames;
  // The render options of options/render_options.h, in its table's order: each one's
  // text and its CLI11 option (count() > 0: given).
  std::vector<std::string> setting_text = std::vector<std::string>(render_options().size());
  std::vector<CLI::Option*> setting_option;
};

void add_render(CLI::App& app, RenderArgs& r);
// The command, every value checked; InputError naming the option otherwise.
Command render_command(RenderArgs& a);

}  // namespace shadecast::cli
