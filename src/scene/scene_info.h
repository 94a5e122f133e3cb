// SPDX-License-Identifier: Apache-2.0
// What `shadecast info` prints about a prepared scene: counts (triangles, objects,
// materials, lights by type) and which parts of the model the scene uses.
#pragma once

#include <string>
#include <vector>

#include "scene/scene.h"

namespace shadecast {

// The counts `info` prints (and `info --json` writes).
struct SceneCounts {
  size_t objects = 0, meshes = 0, spheres = 0, triangles = 0, vertices = 0, materials = 0;
  size_t polygons = 0;  // faces of more than 3 corners (polygons.h)
  size_t lights = 0, point = 0, directional = 0, spot = 0;
};
SceneCounts count_scene(const Scene& scene);

std::string describe_scene(const Scene& scene);

// What the loader accepted but wants said (MTL maps, skipped statements, ...), each
// naming its file and line, in the scene's mesh order: printed by render, sheet and
// info, carried by `info --json` as "warnings".
std::vector<std::string> loader_warnings(const Scene& scene);

// What `info` adds to them about how the scene will look: an OBJ with neither `s` lines
// nor `vn`, read under `rule` obj or all, is averaged across every edge (the lecture's
// rule), so a boxy model renders as a pillow under Gouraud and Phong; said with the
// option that keeps its edges.
std::vector<std::string> smoothing_hints(const Scene& scene, const NormalsRule& rule);

}  // namespace shadecast
