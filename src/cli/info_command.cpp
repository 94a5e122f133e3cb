// SPDX-License-Identifier: Apache-2.0
// `shadecast info`: what a scene holds and the feature set and kernel a render of it
// would use, as text or JSON.
#include <fmt/format.h>

#include "base/cpu_target.h"
#include "cli/command_output.h"
#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/option_checks.h"
#include "cli/machine_output.h"
#include "job/scene_source.h"
#include "scene/obj_scene.h"
#include "scene/scene_info.h"
#include "shade/features.h"

namespace shadecast::cli {
namespace {

// A bare OBJ's camera and lights come from a rule, not a file: said, so the picture's
// framing and light can be read before rendering (docs/scene-format.md, "A bare OBJ").
std::string describe_bare_obj(const Scene& scene) {
  const CameraDesc& c = scene.settings.camera;
  auto vec = [](auto v) { return fmt::format("[{}, {}, {}]", v.x, v.y, v.z); };
  std::string lights;
  for (const Light& l : scene.lights)
    lights += fmt::format("{}{} ({}, colour [{}, {}, {}])", lights.empty() ? "" : ", ", l.name, to_string(l.type),
                          l.color.r, l.color.g, l.color.b);
  return fmt::format("{:<16}framing the model: position {}, look_at {}, fov_y {}, {} x {}\n"
                     "{:<16}{}; ambient [{}, {}, {}] (a bare OBJ's rig: docs/scene-format.md)\n",
                     "camera", vec(c.position), vec(c.look_at), c.fov_y, c.width, c.height, "light rig", lights,
                     scene.ambient.r, scene.ambient.g, scene.ambient.b);
}

}  // namespace

int run_info(const InfoCommand& c) {
  SceneArgument argument = load_scene_argument(c.scene, scene_overrides(c.sets), c.missing_textures);
  const NormalsRule rule = argument.desc.normals;
  const Scene scene = prepare_scene_argument(std::move(argument));
  const FeatureSet features = derive_features(scene, scene.settings);
  const KernelChoice kernel = choose_kernel(features, scene.settings.kernel);
  const CpuTarget target = CpuTarget::from_environment();  // what a render here would run
  // What a render would lose is said before rendering: the loader's warnings (in the
  // JSON as "warnings"), as render says them.
  if (c.json) {
    fmt::print("{}", info_json(scene, features, kernel, target, smoothing_hints(scene, rule)));
  } else {
    print_warnings(scene);
    for (const std::string& hint : smoothing_hints(scene, rule)) print_warning(hint);
    fmt::print("{}{}{}{:<16}{}\n", describe_scene(scene), is_obj_path(c.scene) ? describe_bare_obj(scene) : "",
               describe_features(features, kernel), "isa", target.describe());
  }
  return exit_ok;
}

}  // namespace shadecast::cli
