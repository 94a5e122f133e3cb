// Every scene shipped in scenes/ loads and renders: finite, non-negative pixels and
// something in view. (Rendered small: this checks the scenes, not the speed.)
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "trace/accel.h"
#include "trace/render.h"
#include "scene/scene_loader.h"

using namespace shadecast;

TEST_CASE("every scene in scenes/ renders", "[scenes]") {
  size_t scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(SHADECAST_SOURCE_DIR) + "/scenes")) {
    if (entry.path().extension() != ".json") continue;
    INFO(entry.path().string());
    SceneDesc desc = load_scene(entry.path().string());
    desc.settings.camera.height = std::max(1, desc.settings.camera.height * 160 / desc.settings.camera.width);
    desc.settings.camera.width = 160;
    const Scene scene = prepare_scene(std::move(desc));
    const Accel accel(scene);
    const Framebuffer fb = render(scene, accel, scene.settings);
    size_t covered = 0;
    bool all_finite = true, none_negative = true;
    for (size_t i = 0; i < fb.rgba.size(); ++i) {
      all_finite = all_finite && std::isfinite(fb.rgba[i]);
      none_negative = none_negative && fb.rgba[i] >= 0;
    }
    for (size_t i = 0; i < fb.pixels(); ++i) covered += fb.rgba[4 * i + 3] > 0;
    CHECK(all_finite);
    CHECK(none_negative);
    CHECK(covered > fb.pixels() / 20);
    ++scenes;
  }
  CHECK(scenes >= 8);
}
