// SPDX-License-Identifier: Apache-2.0
#include "cli/machine_output.h"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base/atomic_file.h"
#include "scene/scene_info.h"

namespace shadecast::cli {
namespace {

using nlohmann::ordered_json;

// The feature set's fields by name (shade/features.h, also the library's RenderStats).
ordered_json features_json(const FeatureSet& f) { return ordered_json::parse(feature_set_json(f)); }

ordered_json kernel_json(const KernelChoice& k) {
  return {{"name", k.name()}, {"generic", k.generic}, {"why", k.why}};
}

// The ISA Embree runs and the kernels' clone (cpu_target.h): they change no pixel.
ordered_json isa_json(const CpuTarget& t) {
  return {{"embree", to_string(t.embree)}, {"kernels", to_string(t.kernels)}, {"pinned", t.pinned}};
}

}  // namespace

std::string info_json(const Scene& scene, const FeatureSet& features, const KernelChoice& kernel,
                      const CpuTarget& target, const std::vector<std::string>& hints) {
  const SceneCounts c = count_scene(scene);
  const CameraDesc& cam = scene.settings.camera;
  ordered_json j;
  j["scene"] = scene.path;
  j["image"] = {{"width", cam.width}, {"height", cam.height}, {"supersample", scene.settings.supersample}};
  j["objects"] = {{"total", c.objects}, {"meshes", c.meshes}, {"spheres", c.spheres}};
  j["triangles"] = c.triangles;
  j["vertices"] = c.vertices;
  j["materials"] = c.materials;
  j["lights"] = {{"total", c.lights}, {"point", c.point}, {"directional", c.directional}, {"spot", c.spot}};
  j["features"] = features_json(features);
  j["kernel"] = kernel_json(kernel);
  j["isa"] = isa_json(target);
  std::vector<std::string> warnings = loader_warnings(scene);
  warnings.insert(warnings.end(), hints.begin(), hints.end());
  j["warnings"] = warnings;
  return j.dump(2) + "\n";
}

std::string stats_json(const std::string& scene, const FeatureSet& features, const KernelChoice& kernel,
                       const CpuTarget& target, const std::vector<FrameStats>& frames) {
  ordered_json j;
  j["scene"] = scene;
  j["features"] = features_json(features);
  j["kernel"] = kernel_json(kernel);
  j["isa"] = isa_json(target);
  ordered_json list = ordered_json::array();
  for (const FrameStats& f : frames) {
    ordered_json stages = ordered_json::array();
    for (const StageStats& s : f.stages) {
      ordered_json st{{"name", s.name}, {"seconds", s.seconds}};
      if (s.peak_mb > 0) st["peak_mb"] = s.peak_mb;
      stages.push_back(st);
    }
    list.push_back({{"output", f.output},
                    {"width", f.width},
                    {"height", f.height},
                    {"supersample", f.supersample},
                    {"bvh", f.bvh},
                    {"stages", stages},
                    {"mrays_per_s", f.mrays_per_s},
                    {"nonfinite_pixels", f.nonfinite_pixels}});
  }
  j["frames"] = list;
  double peak = 0;
  for (const FrameStats& f : frames)
    for (const StageStats& s : f.stages) peak = std::max(peak, s.peak_mb);
  j["peak_mb"] = peak;
  return j.dump(2) + "\n";
}

void write_text_file(const std::string& path, const std::string& text) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  // Checked writes: the message says why ("No space left on device", not "cannot write").
  write_bytes_atomically(path, text.data(), text.size());
}

}  // namespace shadecast::cli
