// SPDX-License-Identifier: Apache-2.0
// Validation on models nobody here wrote: every OBJ of Debian's assimp-testmodels that
// loads is validated against OpenGL (small frames), and each verdict is checked against
// the reason the report states for it (docs/validation.md, "What is compared"). Also the
// rules those models need: ns = 0 in Mesa's fixed function (docs/spec.md, "Powers at 0"),
// the MTL warning for it, and that snapping does not excuse a real slip.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "scene/mesh_loader.h"
#include "scene/mtl_reader.h"
#include "scene/scene_loader.h"
#include "shadecast/base/error.h"
#include "trace/accel.h"
#include "trace/render.h"
#include "validate/gl/validate.h"
#include "framed_obj.h"
#include "validate/image_references.h"
#include "validate/pixels.h"

using namespace shadecast;
namespace fs = std::filesystem;

namespace {

constexpr double bound = 1e-4;
const fs::path models = "/usr/share/assimp/models/OBJ";  // scripts/install-deps.sh installs assimp-testmodels

Rasterizer& gl() {
  static Rasterizer r;
  return r;
}

// scenes/NAME at width x height, with the settings the comparisons below use: no
// supersampling, and the id AOV that the pixel classes read.
struct SmallScene {
  Scene scene;
  RenderSettings settings;
};
SmallScene small_scene(const std::string& name, int width, int height) {
  SceneDesc desc = load_scene(std::string(SHADECAST_SOURCE_DIR) + "/scenes/" + name);
  desc.settings.camera.width = width;
  desc.settings.camera.height = height;
  SmallScene s{prepare_scene(desc), {}};
  s.settings = s.scene.settings;
  s.settings.supersample = 1;
  s.settings.aovs.id = true;
  return s;
}


// The verdict against the reason the report gives: held with every compared pixel within
// its bound, or one of the three stated reasons, each checked on the counts it names.
void check_stated_reason(const ModeReport& r, const std::string& text) {
  INFO(r.label << "\n" << text);
  size_t over = 0, by_snap = 0;
  for (size_t k = 0; k < r.pixel_error.size(); ++k) {
    const double own = bound * std::max(1.0f, r.pixel_scale[k]);
    over += r.pixel_error[k] > own + r.pixel_snap[k];
    by_snap += r.pixel_error[k] > own && r.pixel_error[k] <= own + r.pixel_snap[k];
  }
  CHECK(over == r.over_bound(bound));
  if (by_snap > 0) CHECK_THAT(text, Catch::Matchers::Contains(r.label + ": " + std::to_string(by_snap) + " px over"));
  if (r.holds(bound)) {
    CHECK(over == 0);
    return;
  }
  if (r.compared == 0) {
    CHECK_THAT(text, Catch::Matchers::Contains(r.label + ": no pixel compared"));
    return;
  }
  if (r.disagreement() > 0.02) {
    CHECK_THAT(text, Catch::Matchers::Contains(r.label + ": ") && Catch::Matchers::Contains("renderer only"));
    return;
  }
  REQUIRE(over > 0);
  CHECK_THAT(text, Catch::Matchers::Contains(r.label + ": " + std::to_string(over) + " px over the bound"));
  REQUIRE_FALSE(r.worst.empty());
  CHECK(r.worst[0].excess > 0);
  CHECK(r.fit_as_given >= 0);  // the diagnosis ran
}

}  // namespace

TEST_CASE("every assimp OBJ model that renders: validate holds, or says why", "[validate][foreign]") {
  REQUIRE(fs::exists(models));
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(models))
    if (e.path().extension() == ".obj") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  REQUIRE(files.size() >= 20);
  std::vector<std::string> held;
  size_t validated = 0;
  for (const fs::path& f : files) {
    Scene scene;
    try {
      scene = prepare_scene(testing::framed_obj(f.string(), 128, 96));
    } catch (const InputError&) {
      continue;  // refused clearly: test_foreign_inputs.cpp
    }
    if (scene.triangle_count() == 0) continue;  // points and lines only
    ++validated;
    std::string skipped;
    const std::vector<ModeReport> reports = validate(scene, gl(), scene.settings, ValidateOptions{}, &skipped);
    const std::string text = format_reports(reports) + format_explanations(reports, bound) + skipped;
    bool all = true;
    for (const ModeReport& r : reports) {
      check_stated_reason(r, text);
      all = all && r.holds(bound);
    }
    if (all) held.push_back(f.stem().string());
  }
  CHECK(validated >= 15);
  // The models by name: regr01's thin roof edges (held by snapping),
  // WusonOBJ, and box_spaces.mtl's `Ns 0` with Ks > 0 in the fixed-function row.
  for (const char* name : {"regr01", "WusonOBJ", "box_mat_with_spaces", "spider", "box"})
    CHECK(std::find(held.begin(), held.end(), name) != held.end());
}

TEST_CASE("ns = 0: Mesa's fixed function agrees where N.H <= 0 (no 0^0 = 1)", "[validate]") {
  // box_spaces.mtl: Ks 0.9 with Ns 0. Without the 2^-126 shininess Mesa adds the whole
  // Ks at vertices whose averaged normal faces away (differences of most of Ks here).
  const Scene scene = prepare_scene(testing::framed_obj((models / "box_mat_with_spaces.obj").string(), 160, 120));
  ValidateOptions o;
  o.modes = {};
  const std::vector<ModeReport> reports = validate(scene, gl(), scene.settings, o);
  REQUIRE(reports.size() == 1);
  INFO(format_reports(reports));
  CHECK(reports[0].compared > 1000);
  CHECK(reports[0].max_abs < bound);
  CHECK(fixed_function_shininess(0) == std::ldexp(1.0f, -126));
  CHECK(fixed_function_shininess(7) == 7);
}

TEST_CASE("an MTL material with Ks > 0 and Ns 0 is warned about with its file and line", "[validate][mtl]") {
  std::vector<std::string> warnings;
  parse_mtl("newmtl plain\nKs 0 0 0\nNs 0\nnewmtl max\nKd 1 1 1\nNs 0\nKs 0.5 0.5 0.5\n", "dir/a.mtl", warnings);
  const auto it = std::find_if(warnings.begin(), warnings.end(),
                               [](const std::string& w) { return w.find("Ns 0 and Ks > 0") != std::string::npos; });
  REQUIRE(it != warnings.end());
  CHECK_THAT(*it, Catch::Matchers::StartsWith("dir/a.mtl:6: material \"max\""));  // not "plain": its Ks is 0
  warnings.clear();
  parse_mtl("newmtl a\nKs 1 1 1\nNs 10\n", "b.mtl", warnings);
  CHECK(warnings.empty());
}

TEST_CASE("snapping excuses no real slip: ns x 1.1 still fails with the allowance", "[validate]") {
  const auto [scene, settings] = small_scene("showcase.json", 240, 150);
  const RasterFrame truth = gl().render(scene, settings, RasterPipeline::shaders);
  Scene wrong = scene;
  for (Mesh& m : wrong.meshes)
    for (Material& mat : m.materials) mat.ns *= 1.1f;
  const Accel accel(wrong);
  const References refs(wrong, settings, Tolerances{});
  const ModeReport r = compare(wrong, render(wrong, accel, settings), truth, "phong", &refs, bound);
  INFO(format_reports({r}) << format_explanations({r}, bound));
  CHECK_FALSE(r.holds(bound));
  CHECK(r.over_bound(bound) > 100);
  CHECK(r.highlight > 0);
  REQUIRE_FALSE(r.worst.empty());
  CHECK(r.worst[0].kind == std::string("highlight"));
}

TEST_CASE("values above 1 are held to a relative bound: E x max(1, v)", "[validate]") {
  const auto [scene, settings] = small_scene("spotlight.json", 160, 120);
  const Accel accel(scene);
  Framebuffer ray = render(scene, accel, settings);
  for (size_t i = 0; i < ray.pixels(); ++i)
    for (int c = 0; c < 3; ++c) ray.rgba[4 * i + c] *= 4;  // HDR: most lit pixels above 1
  const PixelIds ids = pixel_ids(scene, ray);
  // A "rasterizer" that agrees but for every channel moved by 0.9 E x max(1, v) of its pixel:
  // above 1 that is more than E itself, and still held.
  RasterFrame raster;
  raster.image = ray;
  raster.mesh = ids.mesh;
  raster.triangle = ids.triangle;
  size_t above_one = 0;
  for (size_t i = 0; i < ray.pixels(); ++i) {
    const double v = std::max({ray.rgba[4 * i], ray.rgba[4 * i + 1], ray.rgba[4 * i + 2]});
    above_one += ids.mesh[i] != 0 && v > 1.2;
    for (int c = 0; c < 3; ++c) raster.image.rgba[4 * i + c] = float(ray.rgba[4 * i + c] + 0.9 * bound * std::max(1.0, v));
  }
  REQUIRE(above_one > 100);
  const ModeReport r = compare(scene, ray, raster, "phong");
  INFO(format_reports({r}));
  CHECK(r.max_abs > 1.05 * bound);  // an absolute bound would fail it
  CHECK(r.holds(bound));
  // ... and 1.2 E x max(1, v) fails.
  for (size_t i = 0; i < ray.pixels(); ++i) {
    const double v = std::max({ray.rgba[4 * i], ray.rgba[4 * i + 1], ray.rgba[4 * i + 2]});
    for (int c = 0; c < 3; ++c) raster.image.rgba[4 * i + c] = float(ray.rgba[4 * i + c] + 1.2 * bound * std::max(1.0, v));
  }
  CHECK_FALSE(compare(scene, ray, raster, "phong").holds(bound));
}
