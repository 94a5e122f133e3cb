// Comparison sheets: the panels laid out as promised, and the error sheet ranking the
// modes as the lecture says (flat worst, Phong best) on a coarse sphere.
#include <catch2/catch.hpp>

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include "helpers.h"
#include "scene/mesh_generator.h"
#include "scene/scene_loader.h"
#include "sheet_writer.h"  // the image plugin's (src/image_plugin/)
#include "validate/sheet.h"

using namespace shadecast;

namespace {

Scene coarse_sphere(const testing::TempDir& dir) {
  write_obj(make_uv_sphere(200, 1.0f), dir.file("s.obj"), true);
  const std::string json = R"({
    "camera": {"position": [0, 0, 4], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 36, "width": 96, "height": 80},
    "ambient": [0.1, 0.1, 0.1],
    "objects": [{"mesh": "s.obj", "material": {"ka": [1, 1, 1], "kd": [0.7, 0.3, 0.2], "ks": [0.8, 0.8, 0.8], "ns": 60}}],
    "lights": [{"type": "point", "position": [3, 3, 4], "color": [1, 1, 1]}]})";
  return prepare_scene(parse_scene(json, dir.file("scene.json")));
}

std::pair<int, int> image_size(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  REQUIRE(in);
  return {in->spec().width, in->spec().height};
}

}  // namespace

TEST_CASE("mode and term sheets have one labelled panel each", "[sheet]") {
  testing::TempDir dir;
  const Scene scene = coarse_sphere(dir);
  SheetOptions o;
  const Sheet sheet = make_sheet(scene, scene.settings, o);
  write_sheet(dir.file("modes.png"), sheet.image);
  const auto& modes = sheet.panels;
  REQUIRE(modes.size() == 4);
  CHECK(modes[2].label.find("gouraud") == 0);
  CHECK(modes[2].label.find("224 tris") != std::string::npos);
  CHECK(image_size(dir.file("modes.png")).first == 4 * 96 + 5 * 4);

  o.kind = SheetKind::terms;
  const auto terms = make_sheet(scene, scene.settings, o).panels;
  REQUIRE(terms.size() == 4);
  CHECK(terms[0].label.find("ambient") == 0);
  CHECK(terms[3].label.find("final") == 0);
}

TEST_CASE("the error sheet ranks flat > Gouraud > Phong, as the lecture says", "[sheet]") {
  testing::TempDir dir;
  const Scene scene = coarse_sphere(dir);
  SheetOptions o;
  o.kind = SheetKind::error;
  o.modes = {ShadingMode::flat, ShadingMode::gouraud, ShadingMode::phong};
  const Sheet sheet = make_sheet(scene, scene.settings, o);
  write_sheet(dir.file("err.png"), sheet.image);
  const auto& p = sheet.panels;
  REQUIRE(p.size() == 3);
  INFO(p[0].label << " / " << p[1].label << " / " << p[2].label);
  CHECK(p[0].rmse > p[1].rmse);
  CHECK(p[1].rmse > p[2].rmse);
  CHECK(p[2].rmse < 0.01);  // Phong differs from its own supersampled self by aliasing only
  CHECK(std::filesystem::exists(dir.file("err.png")));
}
