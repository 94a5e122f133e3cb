// SPDX-License-Identifier: Apache-2.0
// The binary end to end: a render writes a readable EXR with the channels asked for;
// bad input gives one message naming the file and field, a non-zero exit, and no
// output file.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fstream>
#include <set>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include "helpers.h"

using Catch::Matchers::Contains;

namespace {

const char* good_scene = R"({
  "camera": {"position": [0, 0, 4], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 32, "height": 24},
  "ambient": [0.1, 0.1, 0.1],
  "objects": [{"mesh": "tri.obj"}],
  "lights": [{"type": "point", "position": [2, 2, 4], "color": [1, 1, 1]}]
})";
const char* tri_obj = "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n";

}  // namespace

TEST_CASE("render writes an EXR with RGBA and the requested AOVs", "[cli]") {
  testing::TempDir dir;
  dir.write("tri.obj", tri_obj);
  const std::string scene = dir.write("s.json", good_scene);
  const auto r = testing::run_shadecast("render " + scene + " -o " + dir.file("out/o.exr") +
                                            " --aov z,n,id --preview " + dir.file("o.png") + " --quiet",
                                        dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  auto in = OIIO::ImageInput::open(dir.file("out/o.exr"));
  REQUIRE(in);
  const OIIO::ImageSpec& spec = in->spec();
  CHECK(spec.width == 32);
  CHECK(spec.height == 24);
  std::vector<std::string> names(spec.channelnames.begin(), spec.channelnames.end());
  for (const char* c : {"R", "G", "B", "A", "Z", "N.X", "N.Y", "N.Z", "id"})
    CHECK(std::find(names.begin(), names.end(), c) != names.end());
  CHECK(std::find(names.begin(), names.end(), "P.X") == names.end());
  // The centre pixel is covered and lit above ambient.
  std::vector<float> px(spec.width * spec.height * 4);
  REQUIRE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, px.data()));
  const size_t c = (12 * 32 + 16) * 4;
  CHECK(px[c + 3] == 1.0f);
  CHECK(px[c] > 0.1f);
  CHECK(std::filesystem::exists(dir.file("o.png")));
  // No temporary file left behind.
  for (auto& e : std::filesystem::directory_iterator(dir.file("out"))) CHECK(e.path().filename() == "o.exr");
}

TEST_CASE("render -o into folders that do not exist yet, given relative to the working folder", "[cli][errors]") {
  // The README's first command writes out/showcase.exr on a fresh clone, where out/ is
  // not there: the early output check must accept a folder it will create.
  testing::TempDir dir;
  dir.write("tri.obj", tri_obj);
  dir.write("s.json", good_scene);
  const auto r = testing::run_shadecast("render s.json -o new/sub/o.exr --preview new/o.png --quiet", dir,
                                        "cd '" + dir.file("") + "' &&");
  INFO(r.output);
  CHECK(r.exit_code == 0);
  CHECK(std::filesystem::exists(dir.file("new/sub/o.exr")));
  CHECK(std::filesystem::exists(dir.file("new/o.png")));
  // A path through a file is still refused, before any work.
  dir.write("plain", "x");
  const auto bad = testing::run_shadecast("render s.json -o plain/o.exr", dir, "cd '" + dir.file("") + "' &&");
  CHECK(bad.exit_code == 1);
  CHECK_THAT(bad.output, Contains("plain is not a folder"));
}

TEST_CASE("command-line overrides apply", "[cli]") {
  testing::TempDir dir;
  dir.write("tri.obj", tri_obj);
  const std::string scene = dir.write("s.json", good_scene);
  const auto r = testing::run_shadecast("render " + scene + " -o " + dir.file("o.exr") +
                                            " --width 16 --shading none --quiet", dir);
  REQUIRE(r.exit_code == 0);
  auto in = OIIO::ImageInput::open(dir.file("o.exr"));
  REQUIRE(in);
  CHECK(in->spec().width == 16);
  CHECK(in->spec().height == 12);  // aspect kept
  std::vector<float> px(16 * 12 * 4);
  REQUIRE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, px.data()));
  const size_t c = (6 * 16 + 8) * 4;
  CHECK(px[c] == Approx(0.8f));  // none: kd of the default material
}

TEST_CASE("bad input: one message with file and field, non-zero exit, no output", "[cli][errors]") {
  testing::TempDir dir;
  dir.write("tri.obj", tri_obj);
  struct Case {
    std::string scene_text, expect;
  };
  std::string typo = good_scene;
  typo.replace(typo.find("\"ambient\""), 9, "\"ambiant\"");
  std::string missing_mesh = good_scene;
  missing_mesh.replace(missing_mesh.find("tri.obj"), 7, "nothere.obj");
  std::string bad_json = good_scene;
  bad_json.replace(bad_json.find("\"objects\""), 1, "");
  const std::vector<Case> cases = {
      {typo, "s.json: ambiant: unknown key"},
      {missing_mesh, "nothere.obj: cannot open mesh file"},
      {bad_json, "s.json:4:"},
  };
  for (const Case& c : cases) {
    const std::string scene = dir.write("s.json", c.scene_text);
    const auto r = testing::run_shadecast("render " + scene + " -o " + dir.file("o.exr"), dir);
    INFO(r.output);
    CHECK(r.exit_code != 0);
    CHECK_THAT(r.output, Contains(c.expect));
    CHECK_FALSE(std::filesystem::exists(dir.file("o.exr")));
  }
  // A bad OBJ (index out of range) names the OBJ and its line.
  dir.write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n");
  const std::string scene = dir.write("s.json", good_scene);
  const auto r = testing::run_shadecast("render " + scene + " -o " + dir.file("o.exr"), dir);
  CHECK(r.exit_code != 0);
  CHECK_THAT(r.output, Contains("tri.obj:4:"));
  CHECK_FALSE(std::filesystem::exists(dir.file("o.exr")));
  // An unknown output format is refused before anything is loaded or rendered: with a
  // scene whose mesh is missing, the format is still the error named.
  const std::string broken = dir.write("broken.json", missing_mesh);
  const auto f = testing::run_shadecast("render " + broken + " -o " + dir.file("o.tga"), dir);
  CHECK(f.exit_code != 0);
  CHECK_THAT(f.output, Contains("unknown image format"));
  CHECK_THAT(f.output, !Contains("cannot open mesh"));
  CHECK_FALSE(std::filesystem::exists(dir.file("o.tga")));
}

TEST_CASE("render with --polygons and --flat-point overrides the scene, and the face AOV is an integer channel", "[cli][polygons]") {
  // A planar trapezoid lit flat: one colour as a polygon, two as its triangles.
  testing::TempDir dir;
  dir.write("tri.obj", "v -1 -1 0\nv 1 -1 0\nv 0.6 1 0\nv -0.6 1 0\nf 1 2 3 4\n");
  const std::string scene = dir.write("s.json", good_scene);
  auto colours = [&](const std::string& options) {
    const auto r = testing::run_shadecast(
        "render " + scene + " -o " + dir.file("o.exr") + " --shading flat --aov face --quiet " + options, dir);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    auto in = OIIO::ImageInput::open(dir.file("o.exr"));
    REQUIRE(in);
    const OIIO::ImageSpec& spec = in->spec();
    REQUIRE(spec.nchannels == 5);
    CHECK(spec.channelnames[4] == "face");
    CHECK(spec.channelformat(4) == OIIO::TypeDesc::UINT32);
    std::vector<float> px(size_t(spec.width) * spec.height * 4);
    REQUIRE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, px.data()));
    std::set<float> seen;
    for (size_t i = 0; i < px.size(); i += 4)
      if (px[i + 3] > 0) seen.insert(px[i]);
    return seen;
  };
  const auto lecture = colours(""), triangles = colours("--polygons triangles"),
             at_vertex = colours("--flat-point first_vertex");
  CHECK(lecture.size() == 1);
  CHECK(triangles.size() == 2);
  REQUIRE(at_vertex.size() == 1);
  CHECK(*at_vertex.begin() != *lecture.begin());
  const auto bad = testing::run_shadecast("render " + scene + " -o " + dir.file("b.exr") + " --polygons quads", dir);
  CHECK(bad.exit_code != 0);
  CHECK_THAT(bad.output, Contains("--polygons: unknown mode \"quads\""));
  const auto info = testing::run_shadecast("info " + scene, dir);
  CHECK_THAT(info.output, Contains("1 faces of more than 3 corners, shaded as polygons (lecture)"));
}

TEST_CASE("info names counts and what the scene uses", "[cli]") {
  testing::TempDir dir;
  dir.write("tri.obj", tri_obj);
  const std::string scene = dir.write("s.json", good_scene);
  const auto r = testing::run_shadecast("info " + scene, dir);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("triangles       1"));
  CHECK_THAT(r.output, Contains("1 point, 0 directional, 0 spot"));
  // The feature set and the kernel it selects (features.h).
  CHECK_THAT(r.output, Contains("light types     point"));
  CHECK_THAT(r.output, Contains("kernel          "));
}

TEST_CASE("mesh writes an OBJ at the requested triangle count", "[cli]") {
  testing::TempDir dir;
  const auto r = testing::run_shadecast("mesh torus -n 800 -o " + dir.file("t.obj"), dir);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("812 triangles"));  // 29 x 14 quads: the nearest grid >= 800
  CHECK(std::filesystem::file_size(dir.file("t.obj")) > 1000);
}

TEST_CASE("render with tile writes an EXR data window and with cameras one frame per camera", "[cli][tile]") {
  testing::TempDir dir;
  dir.write("tri.obj", tri_obj);
  const std::string scene = dir.write("s.json", good_scene);
  const auto r = testing::run_shadecast("render " + scene + " -o " + dir.file("t.exr") + " --tile 1/3 --quiet", dir);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  {
    auto in = OIIO::ImageInput::open(dir.file("t.exr"));
    REQUIRE(in);
    CHECK(in->spec().y == 8);  // rows [8, 16) of 24
    CHECK(in->spec().height == 8);
    CHECK(in->spec().full_height == 24);
    CHECK(in->spec().full_width == 32);
  }
  const std::string cams = dir.write("cams.json", R"([
    {"position": [0, 0, 3], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 50, "width": 20, "height": 10},
    {"position": [1, 0, 3], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 50, "width": 24, "height": 12}])");
  const auto f = testing::run_shadecast("render " + scene + " --cameras " + cams + " -o " + dir.file("f_##.exr") + " --quiet", dir);
  INFO(f.output);
  REQUIRE(f.exit_code == 0);
  {
    auto in = OIIO::ImageInput::open(dir.file("f_01.exr"));
    REQUIRE(in);
    CHECK(in->spec().width == 24);
    CHECK(std::filesystem::exists(dir.file("f_00.exr")));
  }
  const auto bad = testing::run_shadecast("render " + scene + " --cameras " + cams + " --frame 2 -o " + dir.file("g_#.exr"), dir);
  CHECK(bad.exit_code != 0);
  CHECK_THAT(bad.output, Contains("holds 2 cameras"));
  const auto no_hash = testing::run_shadecast("render " + scene + " --cameras " + cams + " -o " + dir.file("g.exr"), dir);
  CHECK(no_hash.exit_code != 0);
  CHECK_THAT(no_hash.output, Contains("run of '#'"));
  const auto bad_tile = testing::run_shadecast("render " + scene + " --tile 3/3 -o " + dir.file("h.exr"), dir);
  CHECK(bad_tile.exit_code != 0);
  CHECK_THAT(bad_tile.output, Contains("--tile 3/3"));
  const std::string bad_cams = dir.write("bad.json", R"([{"position": [0, 0, 3], "look_at": [0, 0, 3], "up": [0, 1, 0], "fov_y": 50, "width": 20, "height": 10}])");
  const auto bc = testing::run_shadecast("render " + scene + " --cameras " + bad_cams + " -o " + dir.file("k_#.exr"), dir);
  CHECK(bc.exit_code != 0);
  CHECK_THAT(bc.output, Contains("bad.json: [0].look_at"));
  CHECK_FALSE(std::filesystem::exists(dir.file("k_0.exr")));
}

TEST_CASE("render with kernel generic writes the same EXR bits and stats name the kernel", "[cli][kernels]") {
  testing::TempDir dir;
  dir.write("tri.obj", tri_obj);
  const std::string scene = dir.write("s.json", good_scene);
  const auto a = testing::run_shadecast("render " + scene + " -o " + dir.file("a.exr") + " --aov z,n --stats --quiet", dir);
  const auto b = testing::run_shadecast("render " + scene + " -o " + dir.file("b.exr") + " --aov z,n --kernel generic --quiet", dir);
  REQUIRE(a.exit_code == 0);
  REQUIRE(b.exit_code == 0);
  CHECK_THAT(a.output, Contains("kernel          phong<"));
  CHECK_THAT(a.output, Contains("trace + shade"));
  auto pixels = [](const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    REQUIRE(in);
    std::vector<float> px(size_t(in->spec().width) * in->spec().height * in->spec().nchannels);
    REQUIRE(in->read_image(0, 0, 0, in->spec().nchannels, OIIO::TypeDesc::FLOAT, px.data()));
    return px;
  };
  const std::vector<float> pa = pixels(dir.file("a.exr")), pb = pixels(dir.file("b.exr"));
  REQUIRE(pa.size() == pb.size());
  CHECK(std::memcmp(pa.data(), pb.data(), pa.size() * sizeof(float)) == 0);
  const auto bad = testing::run_shadecast("render " + scene + " -o " + dir.file("c.exr") + " --kernel fast", dir);
  CHECK(bad.exit_code != 0);
}

TEST_CASE("validate --image: exit 0 held, 3 exceeded, 1 bad input; the JSON report", "[cli][validate]") {
  testing::TempDir dir;
  dir.write("tri.obj", tri_obj);
  const std::string scene = dir.write("s.json", good_scene);
  REQUIRE(testing::run_shadecast("render " + scene + " -o " + dir.file("good.exr") + " --preview " +
                                     dir.file("good.png") + " --quiet", dir).exit_code == 0);
  REQUIRE(testing::run_shadecast("render " + scene + " -o " + dir.file("flat.exr") + " --shading flat --quiet", dir)
              .exit_code == 0);
  REQUIRE(testing::run_shadecast("render " + scene + " -o " + dir.file("small.exr") + " --width 16 --quiet", dir)
              .exit_code == 0);

  const auto held = testing::run_shadecast("validate " + scene + " --image " + dir.file("good.exr") + " --json " +
                                               dir.file("out/r.json") + " --diff " + dir.file("heat.png"), dir);
  INFO(held.output);
  REQUIRE(held.exit_code == 0);
  CHECK_THAT(held.output, Contains("held"));
  CHECK(std::filesystem::exists(dir.file("heat.png")));
  std::ifstream in(dir.file("out/r.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  CHECK(j["verdict"] == "held");
  CHECK(j["width"] == 32);
  CHECK(j["tolerances"]["max_error"] == 1e-4);
  CHECK(j["tolerances"]["coverage_from"] == "alpha");
  CHECK(j["max_abs"] == 0.0);  // the same renderer's own image
  CHECK_FALSE(j.contains("diagnosis"));
  // Judged: the pixels whose 3x3 neighbourhood the image covers (one triangle, so no
  // edges inside), counted here from the file's alpha.
  auto image = OIIO::ImageInput::open(dir.file("good.exr"));
  REQUIRE(image);
  std::vector<float> px(32 * 24 * 4);
  REQUIRE(image->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, px.data()));
  size_t interior = 0;
  for (int y = 1; y < 23; ++y)
    for (int x = 1; x < 31; ++x) {
      bool all = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) all = all && px[4 * ((y + dy) * 32 + x + dx) + 3] > 0.5f;
      interior += all;
    }
  CHECK(interior > 20);
  CHECK(j["judged"] == interior);

  // An EXR with AOV channels: colour read by the channel names.
  REQUIRE(testing::run_shadecast("render " + scene + " -o " + dir.file("aov.exr") + " --aov z,n,id,terms --quiet", dir)
              .exit_code == 0);
  CHECK(testing::run_shadecast("validate " + scene + " --image " + dir.file("aov.exr"), dir).exit_code == 0);

  const auto png = testing::run_shadecast("validate " + scene + " --image " + dir.file("good.png"), dir);
  CHECK(png.exit_code == 0);
  CHECK_THAT(png.output, Contains("coverage from the background colour"));

  const auto exceeded = testing::run_shadecast("validate " + scene + " --image " + dir.file("flat.exr") + " --json " +
                                                   dir.file("bad.json"), dir);
  CHECK(exceeded.exit_code == 3);
  CHECK_THAT(exceeded.output, Contains("EXCEEDED"));
  std::ifstream bad_in(dir.file("bad.json"));
  const nlohmann::json b = nlohmann::json::parse(bad_in);
  CHECK(b["verdict"] == "exceeded");
  CHECK(b["over_bound"].get<size_t>() > 0);
  CHECK(b["diagnosis"]["hypotheses"].size() >= 8);
  // The same image judged as flat, the mode it was rendered in, holds.
  CHECK(testing::run_shadecast("validate " + scene + " --image " + dir.file("flat.exr") + " --mode flat", dir)
            .exit_code == 0);

  const auto size = testing::run_shadecast("validate " + scene + " --image " + dir.file("small.exr"), dir);
  CHECK(size.exit_code == 1);
  CHECK_THAT(size.output, Contains("small.exr: 16 x 12 pixels, but"));
  CHECK_THAT(size.output, Contains("32 x 24"));

  OIIO::ImageBuf grey(OIIO::ImageSpec(32, 24, 1, OIIO::TypeDesc::UINT8));
  REQUIRE(grey.write(dir.file("grey.png")));
  const auto channels = testing::run_shadecast("validate " + scene + " --image " + dir.file("grey.png"), dir);
  CHECK(channels.exit_code == 1);
  CHECK_THAT(channels.output, Contains("grey.png: 1 channel(s); expected RGB or RGBA"));

  // No alpha, and the background is the object's colour: coverage cannot be told.
  const std::string same = dir.write("same.json", R"({
    "camera": {"position": [0, 0, 4], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 32, "height": 24},
    "shading": "none", "background": [0.5, 0.5, 0.5],
    "objects": [{"mesh": "tri.obj", "material": {"kd": [0.5, 0.5, 0.5]}}], "lights": []
  })");
  REQUIRE(testing::run_shadecast("render " + same + " -o " + dir.file("same.png") + " --quiet", dir).exit_code == 0);
  const auto no_alpha = testing::run_shadecast("validate " + same + " --image " + dir.file("same.png"), dir);
  CHECK(no_alpha.exit_code == 1);
  CHECK_THAT(no_alpha.output, Contains("same.png: has no alpha channel"));

  CHECK(testing::run_shadecast("validate " + scene + " --image " + dir.file("good.exr") + " --mode flat,phong", dir)
            .exit_code == 1);
  CHECK(testing::run_shadecast("validate " + scene + " --image " + dir.file("good.bmp"), dir).exit_code == 1);
}

namespace {

// The sRGB code of a linear value at `ev` stops, in double: IEC 61966-2-1's curve on
// v * 2^ev clamped to [0, 1], times 255, rounded half away from zero.
double exposed_code(double v, double ev) {
  const double x = std::clamp(v * std::exp2(ev), 0.0, 1.0);
  return 255 * (x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1 / 2.4) - 0.055);
}

std::vector<float> read_pixels(const std::string& path, int channels, OIIO::TypeDesc type = OIIO::TypeDesc::FLOAT) {
  auto in = OIIO::ImageInput::open(path);
  REQUIRE(in);
  const OIIO::ImageSpec& spec = in->spec();
  std::vector<float> px(size_t(spec.width) * spec.height * channels);
  if (type == OIIO::TypeDesc::UINT8) {
    std::vector<uint8_t> codes(px.size());
    REQUIRE(in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, codes.data()));
    std::copy(codes.begin(), codes.end(), px.begin());
  } else {
    REQUIRE(in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, px.data()));
  }
  return px;
}

}  // namespace

TEST_CASE("render --exposure scales the preview's linear values by 2^EV before the sRGB curve; the EXR is untouched",
          "[cli][exposure]") {
  testing::TempDir dir;
  dir.write("tri.obj", tri_obj);
  const std::string scene = dir.write("s.json", good_scene);
  REQUIRE(testing::run_shadecast("render " + scene + " -o " + dir.file("plain.exr") + " --quiet", dir).exit_code == 0);
  const std::vector<float> plain = read_pixels(dir.file("plain.exr"), 3);
  for (const double ev : {1.5, -2.0, 3.0}) {
    INFO("EV " << ev);
    const std::string exr = dir.file("e.exr"), png = dir.file("e.png");
    const auto r = testing::run_shadecast(
        "render " + scene + " -o " + exr + " --preview " + png + " --exposure " + std::to_string(ev) + " --quiet", dir);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const std::vector<float> linear = read_pixels(exr, 3), codes = read_pixels(png, 3, OIIO::TypeDesc::UINT8);
    CHECK(std::memcmp(linear.data(), plain.data(), plain.size() * sizeof(float)) == 0);  // the EXR as rendered
    REQUIRE(codes.size() == linear.size());
    size_t compared = 0, changed = 0;
    for (size_t i = 0; i < linear.size(); ++i) {
      const double want = exposed_code(linear[i], ev);
      // A value within float's rounding of a half code may round either way.
      if (std::abs(want - std::floor(want) - 0.5) < 1e-3) continue;
      ++compared;
      CHECK(codes[i] == std::floor(want + 0.5));
      changed += std::floor(want + 0.5) != std::floor(exposed_code(linear[i], 0) + 0.5);
    }
    CHECK(compared > linear.size() * 9 / 10);
    CHECK(changed > 0);  // the exposure moved some code: this scene's pixels are not all clamped
  }
}
