// What `shadecast info` prints about a prepared scene: counts (triangles, objects,
// materials, lights by type) and which parts of the model the scene uses.
#pragma once

#include <string>

#include "shadecast/scene/scene.h"

namespace shadecast {

std::string describe_scene(const Scene& scene);

}  // namespace shadecast
