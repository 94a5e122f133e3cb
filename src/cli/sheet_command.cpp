// SPDX-License-Identifier: Apache-2.0
// `shadecast sheet`: the scene's comparison sheet (validate/sheet.h), written by the
// image plugin.
#include <fmt/format.h>

#include "cli/command_output.h"
#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/option_checks.h"
#include "job/frame_output.h"
#include "job/job_inputs.h"
#include "job/scene_source.h"
#include "validate/sheet.h"

namespace shadecast::cli {

int run_sheet(const SheetCommand& c, ImagePlugin& images) {
  const Scene scene = prepare_scene_argument(load_scene_argument(c.scene, scene_overrides(c.sets), c.missing_textures));
  check_job_outputs({{c.output, "-o"}}, scene);
  print_warnings(scene);
  RenderSettings settings = scene.settings;
  settings.threads = c.threads;
  if (c.width) {
    SettingsOverrides panel;
    panel.width = c.width;
    settings.camera = panel.applied_to(settings.camera);
  }
  const ImageFunctions& plugin = images.get();  // a missing plugin is said before the panels are rendered
  const Sheet sheet = make_sheet(scene, settings, c.options);
  make_parent(c.output);
  plugin.write_sheet(c.output, sheet.image);
  for (const SheetPanel& p : sheet.panels) fmt::print("{}\n", p.label);
  return exit_ok;
}

}  // namespace shadecast::cli
