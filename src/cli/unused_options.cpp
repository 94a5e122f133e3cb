// SPDX-License-Identifier: Apache-2.0
#include "cli/unused_options.h"

#include <algorithm>

#include <fmt/format.h>

#include "io/image_formats.h"

namespace shadecast::cli {
namespace {

// What a rule reads: the command, and the job it was made into.
struct Use {
  const RenderCommand& c;
  const RenderJob& job;

  // Some frame renders with a mode among `modes`.
  bool any_shading(std::initializer_list<ShadingMode> modes) const {
    return std::any_of(job.frames.begin(), job.frames.end(), [&](const FrameJob& f) {
      return std::find(modes.begin(), modes.end(), f.settings.shading) != modes.end();
    });
  }
  std::string shading() const { return job.frames.empty() ? "" : to_string(job.frames[0].settings.shading); }
  bool writes_preview() const {
    return !ends_with_exr(c.output) || !c.preview.empty();  // check_render_images refused other formats
  }
  // A map was named, even one left out under --missing-textures warn (its warning says so).
  bool names_maps() const {
    if (!job.scene.textures.empty()) return true;
    for (const Mesh& m : job.scene.meshes)
      for (const std::string& w : m.warnings)
        if (w.find("(--missing-textures warn)") != std::string::npos) return true;
    return false;
  }
};

// One row: the option (its long name), and why it is unused, or "" where it is used.
struct UnusedRule {
  const char* option;
  std::string (*unused)(const Use& u);
};

const UnusedRule unused_rules[] = {
    {"aov",
     [](const Use& u) -> std::string {
       return ends_with_exr(u.c.output) ? ""
                                        : fmt::format("{} is an RGB preview; the AOVs go only into an EXR (give -o x.exr)",
                                                      u.c.output);
     }},
    {"tile",
     [](const Use& u) -> std::string {
       return ends_with_exr(u.c.output) ? ""
                                        : fmt::format("{} is a preview without a data window: it holds the band's rows, "
                                                      "but not where they go (give -o x.exr to assemble the parts)",
                                                      u.c.output);
     }},
    {"exposure",
     [](const Use& u) -> std::string {
       return u.writes_preview() ? ""
                                 : "only a PNG or JPEG preview is exposed, and none is written; the EXR keeps the "
                                   "linear values (give --preview x.png)";
     }},
    {"flat-point",
     [](const Use& u) -> std::string {
       return u.any_shading({ShadingMode::flat}) ? "" : fmt::format("only flat shading uses it; this render is {}", u.shading());
     }},
    {"normals",
     [](const Use& u) -> std::string {
       return u.any_shading({ShadingMode::gouraud, ShadingMode::phong})
                  ? ""
                  : fmt::format("only Gouraud and Phong shading read vertex normals; this render is {}", u.shading());
     }},
    {"specular",
     [](const Use& u) -> std::string {
       return u.any_shading({ShadingMode::flat, ShadingMode::gouraud, ShadingMode::phong})
                  ? ""
                  : "unlit shading (none) has no specular term";
     }},
    {"texture-filter",
     [](const Use& u) -> std::string { return u.names_maps() ? "" : "no material of the scene has a texture map"; }},
    {"missing-textures",
     [](const Use& u) -> std::string { return u.names_maps() ? "" : "no material of the scene names a texture file"; }},
};

}  // namespace

std::vector<std::string> unused_options(const RenderCommand& c, const RenderJob& job) {
  const Use use{c, job};
  std::vector<std::string> out;
  for (const UnusedRule& rule : unused_rules) {
    const auto given = std::find_if(c.given.begin(), c.given.end(), [&](const GivenOption& g) { return g.name == rule.option; });
    if (given == c.given.end()) continue;
    const std::string why = rule.unused(use);
    if (!why.empty()) out.push_back(fmt::format("--{} {}: {}", given->name, given->text, why));
  }
  return out;
}

}  // namespace shadecast::cli
