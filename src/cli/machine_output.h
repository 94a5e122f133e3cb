// SPDX-License-Identifier: Apache-2.0
// What `info --json` and `render --stats-json FILE` write: the same facts as `info` and
// `--stats` print, as JSON for scripts (docs/output.md, "Machine-readable output").
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"
#include "base/cpu_target.h"
#include "shade/features.h"

namespace shadecast::cli {

// One stage of a render as --stats reports it.
struct StageStats {
  std::string name;   // load, bvh build, pre-pass, trace + shade, write
  double seconds = 0;
  double peak_mb = 0;  // the process's high-water mark at the stage's end (0: not measured)
};

struct FrameStats {
  std::string output;
  int width = 0, height = 0, supersample = 1;
  std::string bvh;  // fast | quality
  std::vector<StageStats> stages;
  double mrays_per_s = 0;
  size_t nonfinite_pixels = 0;
};

// `info --json`: the scene's counts, the feature set and the kernel it selects.
// "isa": the ISA a render here runs (SHADECAST_ISA, or the CPU's). "warnings": the
// loader's, then `hints` (scene_info.h, smoothing_hints).
std::string info_json(const Scene& scene, const FeatureSet& features, const KernelChoice& kernel,
                      const CpuTarget& target, const std::vector<std::string>& hints = {});
// `render --stats-json`: the feature set, the kernel and every frame's stages.
std::string stats_json(const std::string& scene, const FeatureSet& features, const KernelChoice& kernel,
                       const CpuTarget& target, const std::vector<FrameStats>& frames);
// Writes `text` to `path` whole or not at all (the parent folder is made).
void write_text_file(const std::string& path, const std::string& text);

}  // namespace shadecast::cli
