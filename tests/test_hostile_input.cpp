// SPDX-License-Identifier: Apache-2.0
// Input a hostile user would try (issue 17): each family is refused with a message
// naming the file and the field or option, or rendered right; none is accepted and
// rendered wrong.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <unistd.h>
#include <fmt/format.h>
#include <sys/stat.h>

#include "helpers.h"
#include "shadecast/base/error.h"
#include "base/arena_threads.h"
#include "base/exr_header_check.h"
#include "base/input_file.h"
#include "scene/lights.h"
#include "scene/mesh_loader.h"
#include "scene/scene.h"
#include "scene/scene_loader.h"
#include "trace/accel.h"
#include "trace/camera.h"
#include "trace/render.h"

using namespace shadecast;
using Catch::Matchers::Contains;

namespace {

const std::string camera =
    R"("camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 48, "height": 36})";

std::string scene_with_light(const std::string& light) {
  return std::string("{") + camera + R"(, "ambient": [0.1, 0.1, 0.1],
    "objects": [{"sphere": {"center": [0, 0, 0], "radius": 1},
                 "material": {"kd": [0.6, 0.5, 0.4], "ks": [0.3, 0.3, 0.3], "ns": 20}}],
    "lights": [)" + light + "]}";
}

Framebuffer render_text(const std::string& text) {
  const Scene scene = prepare_scene(parse_scene(text, "/scenes/s.json"));
  const Accel accel(scene);
  RenderReport report;
  Framebuffer fb = render(scene, accel, scene.settings, &report);
  REQUIRE(report.nonfinite_pixels == 0);
  return fb;
}

}  // namespace

TEST_CASE("tiny and huge directions are normalised right", "[hostile]") {
  // By hand: [1e-30, 0, 0] is +x, [3e-30, 4e-30, 0] is (0.6, 0.8, 0); float's |v|^2
  // underflows to 0 for both. [3e30, 4e30, 0] overflows it.
  std::vector<LightDesc> d(3);
  d[0].type = LightType::directional;
  d[0].direction = {1e-30f, 0, 0};
  d[1].type = LightType::spot;
  d[1].direction = {3e-30f, 4e-30f, 0};
  d[1].cutoff_deg = 30;
  d[2].type = LightType::directional;
  d[2].direction = {3e30f, 4e30f, 0};
  const std::vector<Light> l = prepare_lights(d);
  CHECK(l[0].to_light == Vec3{-1, 0, 0});
  CHECK(l[1].axis.x == Approx(0.6f).epsilon(1e-7));
  CHECK(l[1].axis.y == Approx(0.8f).epsilon(1e-7));
  CHECK(l[1].axis.z == 0);
  CHECK(l[2].to_light.x == Approx(-0.6f).epsilon(1e-7));
  CHECK(l[2].to_light.y == Approx(-0.8f).epsilon(1e-7));

  // A light along a tiny direction lights the scene exactly as along the unit one.
  for (const char* type : {R"("type": "directional")", R"("type": "spot", "position": [0, 0, 6], "cutoff_deg": 30)"}) {
    INFO(type);
    const auto light = [&](const char* dir) {
      return fmt::format(R"({{{}, "direction": {}, "color": [1, 1, 1]}})", type, dir);
    };
    const Framebuffer tiny = render_text(scene_with_light(light("[0, 0, -1e-30]")));
    const Framebuffer unit = render_text(scene_with_light(light("[0, 0, -1]")));
    CHECK(std::memcmp(tiny.rgba.data(), unit.rgba.data(), unit.rgba.size() * sizeof(float)) == 0);
    CHECK(unit.rgba[4 * unit.index(24, 18)] > 0.5f);  // lit: ka*Ia + kd*Il at least
  }

  // A camera 3e38 from what it looks at: the view direction is -z, not "parallel to up".
  const std::string far = R"({"camera": {"position": [0, 0, 3e38], "look_at": [0, 0, 0], "up": [0, 1, 0],
    "fov_y": 40, "width": 8, "height": 8}, "objects": [{"sphere": {"center": [0, 0, 0], "radius": 1}}], "lights": []})";
  const SceneDesc s = parse_scene(far, "/scenes/far.json");
  const Camera c = Camera::from(s.settings.camera, s.settings.camera.position);
  CHECK(c.fwd == Vec3{0, 0, -1});
  CHECK(c.right == Vec3{1, 0, 0});
}

TEST_CASE("attenuation that would overflow float is refused with the reason", "[hostile]") {
  // 1 / 1e-45 = 7e44 is beyond float: the lit side was inf, the unlit inf * 0 = NaN.
  const std::string bad = scene_with_light(
      R"({"type": "point", "position": [0, 0, 3], "color": [1, 1, 1], "attenuation": [1e-45, 0, 0]})");
  CHECK_THROWS_WITH(prepare_scene(parse_scene(bad, "/scenes/s.json")),
                    Contains("/scenes/s.json") && Contains("lights[0].attenuation") && Contains("1e+30"));
  // a0 = 0 with a tiny a2: the peak at the clamped distance (1e-6 of the scene's size
  // 2 sqrt(3)) is 1 / (1e-20 (3.46e-6)^2) = 8.3e30: refused; a2 = 1e-17 (8.3e27) is not.
  CHECK_THROWS(prepare_scene(parse_scene(scene_with_light(
      R"({"type": "spot", "position": [0, 0, 3], "direction": [0, 0, -1], "cutoff_deg": 40, "color": [1, 1, 1],
          "attenuation": [0, 0, 1e-20]})"), "/scenes/s.json")));
  const Framebuffer ok = render_text(scene_with_light(
      R"({"type": "spot", "position": [0, 0, 3], "direction": [0, 0, -1], "cutoff_deg": 40, "color": [1, 1, 1],
          "attenuation": [0, 0, 1e-17]})"));
  for (float v : ok.rgba) REQUIRE(std::isfinite(v));
  // A colour whose product with the material leaves float: ka Ia + I_l (kd + ks) =
  // 0.1 * 0.2 + 1e31 * 0.9 = 9e30, over 1e30; 1e29 gives 9e28 and renders finite.
  const auto colour = [](const char* c) {
    return scene_with_light(std::string(R"({"type": "directional", "direction": [0, 0, -1], "color": )") + c + "}");
  };
  CHECK_THROWS_WITH(prepare_scene(parse_scene(colour("[1e31, 1, 1]"), "/scenes/s.json")),
                    Contains("/scenes/s.json: lights: the brightest value") && Contains("9e+30"));
  // The equation is linear in I_l: red is 1e29 times the light's share of a unit light's.
  const Framebuffer bright = render_text(colour("[1e29, 1, 1]")), unit = render_text(colour("[1, 1, 1]"));
  const size_t centre = 4 * unit.index(24, 18);
  CHECK(bright.rgba[centre] == Approx(1e29 * (double(unit.rgba[centre]) - 0.1 * 0.2)).epsilon(1e-5));
}

TEST_CASE("a number float cannot hold is refused with its own value, not as 0", "[hostile]") {
  const std::string tiny = std::string("{") + camera + R"(, "objects": [{"sphere": {"center": [0, 0, 0], "radius": 1e-50}}],
    "lights": []})";
  CHECK_THROWS_WITH(parse_scene(tiny, "/scenes/s.json"),
                    Contains("objects[0].sphere.radius: 1e-50 is below float's smallest value"));
  const std::string huge = std::string("{") + camera + R"(, "objects": [{"sphere": {"center": [0, 0, 0], "radius": 1.7976931348623157e308}}],
    "lights": []})";
  // %g-style, not DBL_MAX's 309 digits.
  CHECK_THROWS_WITH(parse_scene(huge, "/scenes/s.json"), Contains("(got 1.79769e+308)"));
}

TEST_CASE("duplicated keys, a NUL byte and over-long light names are refused", "[hostile]") {
  const std::string dup = scene_with_light(R"({"type": "point", "position": [0, 0, 3], "color": [1, 1, 1], "color": [0, 0, 0]})");
  CHECK_THROWS_WITH(parse_scene(dup, "/scenes/s.json"),
                    Contains("/scenes/s.json") && Contains("lights[0].color") && Contains("duplicate key"));
  const std::string top = std::string("{") + camera + ", " + camera.substr(0, camera.size() - 1) + R"(, "objects": [], "lights": []})";
  CHECK_THROWS_WITH(parse_scene(top, "/scenes/s.json"), Contains("camera: duplicate key"));
  // Two objects with the same keys are not duplicates.
  CHECK_NOTHROW(parse_scene(scene_with_light(R"({"type": "point", "position": [0, 0, 3], "color": [1, 1, 1]},
                                                {"type": "point", "position": [0, 0, 3], "color": [1, 1, 1]})"),
                            "/scenes/s.json"));

  const std::string with_nul = scene_with_light("") + std::string("\n\0{\"x\": 1}", 10);
  CHECK_THROWS_WITH(parse_scene(with_nul, "/scenes/s.json"), Contains("/scenes/s.json:5:1:") && Contains("NUL byte"));

  auto named = [](size_t n) {
    return scene_with_light(R"({"type": "point", "name": ")" + std::string(n, 'a') +
                            R"(", "position": [0, 0, 3], "color": [1, 1, 1]})");
  };
  // light.<name>.R is OpenEXR's 255-byte limit at 247 characters.
  CHECK(max_light_name_length == 247);
  CHECK_NOTHROW(parse_scene(named(247), "/scenes/s.json"));
  CHECK_THROWS_WITH(parse_scene(named(248), "/scenes/s.json"), Contains("lights[0].name") && Contains("at most 247"));
}

TEST_CASE("every input file is a regular file of bounded size, or refused saying what it is", "[hostile]") {
  testing::TempDir dir;
  const std::string fifo = dir.file("pipe");
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  std::filesystem::create_symlink(dir.file("loop-b"), dir.file("loop-a"));
  std::filesystem::create_symlink(dir.file("loop-a"), dir.file("loop-b"));
  CHECK_THROWS_WITH(load_scene(fifo), Contains("pipe: cannot open scene file: is a FIFO"));  // did not block
  CHECK_THROWS_WITH(load_scene(dir.path().string()), Contains("is a directory"));
  CHECK_THROWS_WITH(load_obj(dir.file("loop-a")), Contains("cannot open mesh file: too many levels of symbolic links"));
  CHECK_THROWS_WITH(load_obj("/dev/zero"), Contains("/dev/zero: cannot open mesh file: is a device"));
  CHECK_THROWS_WITH(load_obj(dir.path().string()), Contains("cannot open mesh file: is a directory"));

  // mtllib naming a FIFO or /dev/zero: refused (it used to hang or fill the memory).
  for (const std::string& mtl : {fifo, std::string("/dev/zero")}) {
    const std::string obj = dir.write("m.obj", "mtllib " + mtl + "\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    CHECK_THROWS_WITH(load_obj(obj), Contains(mtl) && Contains("cannot open material file"));
  }
  // A missing MTL is still only a warning.
  const Mesh m = load_obj(dir.write("n.obj", "mtllib none.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  CHECK(m.triangles.size() == 1);

  // Over the scene file's bound (a sparse file: no disk used).
  const std::string big = dir.file("big.json");
  std::filesystem::resize_file(dir.write("big.json", "{"), max_scene_file_bytes + 1);
  // One byte over: in bytes, where MiB to one decimal would print both as 16.0 MiB.
  CHECK_THROWS_WITH(load_scene(big), Contains("big.json: cannot open scene file: is 16777217 bytes") &&
                                         Contains("at most 16777216 bytes"));
}

TEST_CASE("the command line's numbers are parsed strictly and derived sizes checked", "[hostile][cli]") {
  testing::TempDir dir;
  const std::string tall = dir.write("tall.json", std::string("{") + (R"("camera": {"position": [0, 0, 5], "look_at": [0, 0, 0],
    "up": [0, 1, 0], "fov_y": 40, "width": 1, "height": 65536}, "objects": [{"sphere": {"center": [0, 0, 0], "radius": 1}}],
    "lights": []})"));
  const std::string out = dir.file("o.exr");
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      // 65536 x 65536 / 1 wrapped around int; now said with the aspect ratio.
      {"render " + tall + " -o " + out + " --width 65536", "makes the height 4294967296, over 65536"},
      {"render " + tall + " -o " + out + " --tile 4294967296/4294967297", "n = 4294967297: must be an integer in [1, 65536]"},
      {"render " + tall + " -o " + out + " --tile 1/2x", "not an integer"},
      {"render " + tall + " -o " + out + " --supersample 0x10", "0x10: not an integer"},
      {"render " + tall + " -o " + out + " --width 99999999999999999999", "must be an integer in [1, 65536]"},
      {"mesh sphere --radius nan -o " + dir.file("m.obj"), "nan: must be a finite number > 0"},
      {"validate " + tall + " --max-error nan", "nan: must be a finite number >= 0"},
      {"validate " + tall + " --mode \"\"", "--mode: an empty value"},
      {"validate " + tall + " --mode ,", "names no mode"},
  };
  for (const Case& c : cases) {
    const auto r = testing::run_shadecast(c.args, dir);
    INFO(c.args << "\n" << r.output);
    CHECK(r.exit_code != 0);
    CHECK_THAT(r.output, Contains(c.expect));
    CHECK_FALSE(std::filesystem::exists(out));
    CHECK_FALSE(std::filesystem::exists(dir.file("m.obj")));
  }
}

TEST_CASE("outputs, sequences and memory are checked before any work; unused input is warned about", "[hostile][cli]") {
  testing::TempDir dir;
  const std::string body = std::string("{") + camera + R"(, "objects": [{"sphere": {"center": [0, 0, 0], "radius": 1}}],
    "lights": [{"type": "directional", "direction": [0, 0, -1], "color": [1, 1, 1]}]})";
  const std::string scene = dir.write("s.json", body);
  const std::string scene_exr = dir.write("scene.exr", body);  // a scene named like an image
  const std::string cams = dir.write("cams.json", R"([
    {"position": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 32, "height": 24},
    {"position": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 32, "height": 2}])");
  std::filesystem::create_directories(dir.file("folder.exr"));
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"render " + scene_exr + " -o " + scene_exr, "is the input file"},
      {"render " + scene + " -o " + dir.file("folder.exr"), "is a directory"},
      {"render " + scene + " -o " + dir.file("p.png") + " --preview " + dir.file("./p.png"), "is the -o image itself"},
      {"render " + scene + " -o " + dir.file(std::string(245, 'x') + ".exr"), "name is too long"},
      {"render " + scene + " -o " + dir.file("s.json/x.exr"), "is not a folder"},
      // Frame 1 cannot be cut in 3 bands: said before frame 0 is written.
      {"render " + scene + " --cameras " + cams + " -o " + dir.file("f_#.exr") + " --tile 1/3",
       "needs n <= the image height (2) (frame 1 of"},
      // 2^32 pixels x 44 bytes (RGBA 16, Z 4, N 12, P 12), framebuffer and packed EXR:
      // 2^32 x 88 = 352 GiB, refused up front with the figure.
      {"render " + scene + " -o " + dir.file("big.exr") + " --width 65536 --height 65536 --aov z,n,p",
       "needs about 352.00 GiB, more than the"},
  };
  for (const Case& c : cases) {
    const auto r = testing::run_shadecast(c.args, dir);
    INFO(c.args << "\n" << r.output);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Contains(c.expect));
    CHECK_THAT(r.output, !Contains("wrote"));
  }
  CHECK(testing::run_shadecast("info " + scene_exr, dir).exit_code == 0);  // the scene is intact
  CHECK_FALSE(std::filesystem::exists(dir.file("f_0.exr")));
  CHECK_FALSE(std::filesystem::exists(dir.file("big.exr")));

  // Accepted and not used: a warning naming the option.
  const auto png = testing::run_shadecast("render " + scene + " -o " + dir.file("p.png") + " --aov z --tile 0/2", dir);
  INFO(png.output);
  CHECK(png.exit_code == 0);
  CHECK_THAT(png.output, Contains("warning: --aov z:") && Contains("AOVs go only into an EXR"));
  CHECK_THAT(png.output, Contains("warning: --tile 0/2:") && Contains("without a data window"));
}

TEST_CASE("a full stdout is an error, not exit 0", "[hostile][cli]") {
  testing::TempDir dir;
  const std::string scene = dir.write("s.json", scene_with_light(R"({"type": "directional", "direction": [0, 0, -1], "color": [1, 1, 1]})"));
  const int status = std::system((std::string(SHADECAST_BIN) + " info " + scene + " > /dev/full 2> " + dir.file("err")).c_str());
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 1);
  std::ifstream in(dir.file("err"));
  const std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK_THAT(err, Contains("cannot write to standard output"));
}

TEST_CASE("MTL colours: one value is grey, a malformed number is refused, unused statements warned", "[hostile]") {
  const std::string obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n";
  // The MTL format: "Kd r [g b]": with r alone, g and b equal r.
  const Mesh grey = parse_obj(obj, "newmtl a\nKd 0.5\nd 0.5\nmap_Ns t.png\n", "m.obj");
  REQUIRE(grey.materials.size() == 1);
  CHECK(grey.materials[0].kd == Rgb{0.5f, 0.5f, 0.5f});
  std::string warnings;
  for (const std::string& w : grey.warnings) warnings += w + "\n";
  CHECK_THAT(warnings, Contains("`d`") && Contains("`map_Ns`") && Contains("not used by the renderer"));
  CHECK_THROWS_WITH(parse_obj(obj, "newmtl a\nKd 0.5x 1 1\n", "m.obj"),
                    Contains("m.mtl:2:4") && Contains("\"0.5x\" is not a number"));
}

TEST_CASE("running out of memory is one message and exit 1, with no file left", "[hostile][cli]") {
#if defined(__SANITIZE_ADDRESS__)
  WARN("skipped: AddressSanitizer's shadow memory does not start under ulimit -v");
#else
  testing::TempDir dir;
  // 2^28 triangles need several GB; the address space is limited to 1 GB.
  const auto r = testing::run_shadecast("mesh sphere -n 268435456 -o " + dir.file("big.obj"), dir, "ulimit -v 1000000;");
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("shadecast: error: out of memory"));
  CHECK_THAT(r.output, !Contains("std::bad_alloc"));
  CHECK_FALSE(std::filesystem::exists(dir.file("big.obj")));
#endif
}

// Issue 33, family 1: every image is sized before it is decoded. A 16 x 16 JPEG or TIFF
// whose header is patched to claim 65500 x 65500 (60000 x 60000) made OpenImageIO try a
// 51 GB allocation and crash (SIGSEGV) in render, with --missing-textures warn and in
// Python; a JPEG claiming 4000 x 4000 over 16 x 16 of data rendered the decoder's fill.
namespace {

std::string small_image(const testing::TempDir& dir, const std::string& name) {
  std::vector<unsigned char> px(16 * 16 * 3);
  for (size_t i = 0; i < px.size(); ++i) px[i] = (unsigned char)(i % 251);
  auto out = OIIO::ImageOutput::create(dir.file(name));
  REQUIRE(out);
  REQUIRE(out->open(dir.file(name), OIIO::ImageSpec(16, 16, 3, OIIO::TypeDesc::UINT8)));
  REQUIRE(out->write_image(OIIO::TypeDesc::UINT8, px.data()));
  out->close();
  std::ifstream in(dir.file(name), std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The JPEG's baseline frame header (SOF0) set to width x height.
std::string forged_jpeg(std::string jpeg, unsigned width, unsigned height) {
  const size_t sof = jpeg.find("\xff\xc0");
  REQUIRE(sof != std::string::npos);
  jpeg[sof + 5] = char(height >> 8), jpeg[sof + 6] = char(height & 255);
  jpeg[sof + 7] = char(width >> 8), jpeg[sof + 8] = char(width & 255);
  return jpeg;
}

// The little-endian TIFF's ImageWidth (256) and ImageLength (257) set in its first IFD.
std::string forged_tiff(std::string tiff, unsigned width, unsigned height) {
  REQUIRE(tiff.compare(0, 4, std::string("II*\0", 4)) == 0);
  auto u16 = [&](size_t at) { return unsigned((unsigned char)tiff[at]) | unsigned((unsigned char)tiff[at + 1]) << 8; };
  auto put = [&](size_t at, unsigned v, int bytes) {
    for (int b = 0; b < bytes; ++b) tiff[at + size_t(b)] = char((v >> (8 * b)) & 255);
  };
  const size_t ifd = u16(4) | size_t(u16(6)) << 16;
  for (unsigned e = 0; e < u16(ifd); ++e) {
    const size_t at = ifd + 2 + 12 * e;
    const unsigned tag = u16(at), type = u16(at + 2);
    if (tag == 256 || tag == 257) put(at + 8, tag == 256 ? width : height, type == 3 ? 2 : 4);
  }
  return tiff;
}

}  // namespace

TEST_CASE("every image is sized before it is decoded: a forged or truncated header is one error naming the file",
          "[hostile][cli][textures]") {
  testing::TempDir dir;
  const std::string jpeg = small_image(dir, "small.jpg"), tiff = small_image(dir, "small.tif");
  dir.write("big.jpg", forged_jpeg(jpeg, 65500, 65500));
  dir.write("big.tif", forged_tiff(tiff, 60000, 60000));
  dir.write("short.jpg", forged_jpeg(jpeg, 4000, 4000));
  dir.write("scene.json", R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "up": [0, 1, 0],
    "fov_y": 60, "width": 16, "height": 16}, "objects": [{"mesh": "quad.obj"}],
    "lights": [{"type": "directional", "direction": [0, 0, -1], "color": [1, 1, 1]}]})");
  dir.write("quad.obj", "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                        "usemtl tex\nf 1/1 2/2 3/3 4/4\n");
  struct Case {
    const char* file;
    const char* says;   // besides the file's name
    const char* bytes;  // what the map's load holds: 3 8-bit codes, the RGB float pyramid (16 bytes)
  };
  for (const Case c : {Case{"big.jpg", "its header claims 65500 x 65500 pixels of 3 channels; decoding it needs",
                            "81514750000 bytes"},
                       Case{"big.tif", "its header claims 60000 x 60000 pixels of 3 channels; decoding it needs",
                            "68400000000 bytes"},
                       Case{"short.jpg", "premature end of data segment", "short.jpg\")"}}) {
    INFO(c.file);
    dir.write("quad.mtl", fmt::format("newmtl tex\nKd 0.8 0.8 0.8\nmap_Kd {}\n", c.file));
    const std::string out = dir.file("x.exr");
    const auto r = testing::run_shadecast("render " + dir.file("scene.json") + " -o " + out + " --quiet", dir);
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Contains(std::string(c.file) + "\" cannot be decoded") && Contains(c.says) &&
                             Contains(c.bytes));
    CHECK_THAT(r.output, !Contains("OIIO DEBUG") && !Contains("libpng") && !Contains("Premature"));
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(out));
    // Under --missing-textures warn the map is one warning and the constant is rendered.
    const auto w = testing::run_shadecast(
        "render " + dir.file("scene.json") + " -o " + out + " --missing-textures warn", dir);
    INFO(w.output);
    CHECK(w.exit_code == 0);
    CHECK_THAT(w.output, Contains(c.says) && Contains("--missing-textures warn"));
    std::filesystem::remove(out);
    // The same file judged by validate --image: refused before it is decoded, naming it.
    dir.write("quad.mtl", "newmtl tex\nKd 0.8 0.8 0.8\n");
    const auto v = testing::run_shadecast("validate " + dir.file("scene.json") + " --image " + dir.file(c.file), dir);
    INFO(v.output);
    CHECK(v.exit_code == 1);
    CHECK_THAT(v.output, Contains(dir.file(c.file)) && Contains(c.says) && !Contains("OIIO DEBUG"));
  }
}

TEST_CASE("a forged or cut PNG is one line naming the file and none of the decoders' own lines",
          "[hostile][cli][textures]") {
  // OpenImageIO's open joins what libpng said with newlines: a PNG cut after its
  // signature was two lines, "Read error: hit end of file" then "PNG read error: ...".
  testing::TempDir dir;
  const std::string png = small_image(dir, "small.png");
  std::string patched = png;  // IHDR's width (bytes 16-19) set to 65500, its CRC left
  patched[18] = char(0xff), patched[19] = char(0xdc);
  dir.write("forged.png", patched);
  dir.write("cut.png", png.substr(0, 8));
  dir.write("scene.json", R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "up": [0, 1, 0],
    "fov_y": 60, "width": 16, "height": 16}, "objects": [{"mesh": "quad.obj"}],
    "lights": [{"type": "directional", "direction": [0, 0, -1], "color": [1, 1, 1]}]})");
  dir.write("quad.obj", "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                        "usemtl tex\nf 1/1 2/2 3/3 4/4\n");
  for (const char* file : {"forged.png", "cut.png"}) {
    INFO(file);
    dir.write("quad.mtl", fmt::format("newmtl tex\nKd 0.8 0.8 0.8\nmap_Kd {}\n", file));
    const auto r = testing::run_shadecast("render " + dir.file("scene.json") + " -o " + dir.file("x.exr") + " --quiet", dir);
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Contains(std::string(file) + "\" cannot be decoded"));
    CHECK_THAT(r.output, !Contains("OIIO DEBUG") && !Contains("libpng"));
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
    dir.write("quad.mtl", "newmtl tex\nKd 0.8 0.8 0.8\n");
    const auto v = testing::run_shadecast("validate " + dir.file("scene.json") + " --image " + dir.file(file), dir);
    INFO(v.output);
    CHECK(v.exit_code == 1);
    std::string error;  // the error line, apart from the notes validate prints
    for (size_t b = 0, e; b < v.output.size(); b = e + 1) {
      e = std::min(v.output.find('\n', b), v.output.size());
      const std::string line = v.output.substr(b, e - b);
      if (line.find("note:") != 0) error += line + "\n";
    }
    CHECK_THAT(error, Contains(dir.file(file) + ": cannot read image:") && !Contains("OIIO DEBUG"));
    CHECK(std::count(error.begin(), error.end(), '\n') == 1);
  }
}

// Issue 33, family 1, the EXR header: OpenEXR allocates each attribute's declared size
// before it reads the value, so a 455-byte map whose capDate string claimed 1.1 GB took
// 7.6 s and 1.2 GB of memory in render before its one-line refusal. base/exr_header_check
// walks the header first; here a small valid EXR with one string attribute has that
// attribute's size patched to 1e9 in its bytes, and every front end that hands a user's
// EXR to OpenEXR or OpenImageIO must refuse it with the walk's line.
namespace {

// A 16 x 16 float RGB EXR written by OpenImageIO, `parts` subimages, each with a capDate
// string attribute (OpenImageIO's "DateTime").
std::string small_exr(const testing::TempDir& dir, const std::string& name, int parts = 1) {
  std::vector<float> px(16 * 16 * 3);
  for (size_t i = 0; i < px.size(); ++i) px[i] = float(i % 17) / 16.0f;
  OIIO::ImageSpec spec(16, 16, 3, OIIO::TypeDesc::FLOAT);
  spec.attribute("DateTime", "2026:12:22 07:34:01");
  const std::vector<OIIO::ImageSpec> specs(size_t(parts), spec);
  auto out = OIIO::ImageOutput::create(dir.file(name));
  REQUIRE(out);
  REQUIRE(out->open(dir.file(name), parts, specs.data()));
  for (int p = 0; p < parts; ++p) {
    if (p > 0) REQUIRE(out->open(dir.file(name), specs[size_t(p)], OIIO::ImageOutput::AppendSubimage));
    REQUIRE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
  }
  out->close();
  std::ifstream in(dir.file(name), std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Where the size field of the `nth` capDate attribute starts (the layout: name, null,
// type "string", null, then the int32 size).
size_t capdate_size_at(const std::string& exr, int nth = 1) {
  const std::string key("capDate\0string\0", 15);
  size_t at = std::string::npos;
  for (int k = 0; k < nth; ++k) at = exr.find(key, at == std::string::npos ? 0 : at + 1);
  REQUIRE(at != std::string::npos);
  return at + key.size();
}

std::string with_size(std::string exr, size_t size_at, uint32_t size) {
  for (size_t b = 0; b < 4; ++b) exr[size_at + b] = char((size >> (8 * b)) & 255);
  return exr;
}

// The walk's refusal of a capDate declaring `size` bytes with its size field at `size_at`:
// what is left is the file after the field, counted here from the file's own length.
std::string capdate_refusal(const std::string& exr, size_t size_at, const char* part = "") {
  return fmt::format("its OpenEXR header{}'s attribute \"capDate\" (string) declares 1000000000 bytes, but only {} "
                     "bytes are left in the file",
                     part, exr.size() - size_at - 4);
}

}  // namespace

TEST_CASE("an EXR header is walked before OpenEXR reads it: an attribute larger than the file is refused",
          "[hostile][textures]") {
  testing::TempDir dir;
  const std::string exr = small_exr(dir, "small.exr");
  const size_t at = capdate_size_at(exr);
  CHECK(exr_header_refusal(dir.file("small.exr")).empty());
  dir.write("big.exr", with_size(exr, at, 1000000000));
  CHECK(exr_header_refusal(dir.file("big.exr")) == capdate_refusal(exr, at));
  // One byte more than is left, and exactly what is left: the bound is the file's end.
  const uint32_t left = uint32_t(exr.size() - at - 4);
  dir.write("over.exr", with_size(exr, at, left + 1));
  CHECK_THAT(exr_header_refusal(dir.file("over.exr")), Contains(fmt::format("declares {} bytes", left + 1)));
  dir.write("fits.exr", with_size(exr, at, left));
  CHECK_THAT(exr_header_refusal(dir.file("fits.exr")), Contains("runs off the end of the file") &&
                                                           Contains(fmt::format("({} bytes)", exr.size())));
  dir.write("negative.exr", with_size(exr, at, 0x80000000u));
  CHECK_THAT(exr_header_refusal(dir.file("negative.exr")), Contains("declares -2147483648 bytes"));
  // Cut inside capDate's type name: the header runs off the end.
  dir.write("cut.exr", exr.substr(0, at - 3));
  CHECK(exr_header_refusal(dir.file("cut.exr")) ==
        fmt::format("its OpenEXR header runs off the end of the file ({} bytes) in attribute \"capDate\"'s type",
                    at - 3));
  // A multi-part file: every part's header is walked, the second one's named.
  const std::string two = small_exr(dir, "two.exr", 2);
  REQUIRE((unsigned char)two[5] & 0x10);  // the version field's multi-part bit (bit 12)
  CHECK(exr_header_refusal(dir.file("two.exr")).empty());
  const size_t second = capdate_size_at(two, 2);
  dir.write("two-big.exr", with_size(two, second, 1000000000));
  CHECK(exr_header_refusal(dir.file("two-big.exr")) == capdate_refusal(two, second, " (part 2)"));
  // A version other than 2 (the version field's low byte) is not walked.
  std::string v3 = exr;
  v3[4] = 3;
  dir.write("v3.exr", v3);
  CHECK(exr_header_refusal(dir.file("v3.exr")) == "OpenEXR file version 3; OpenEXR reads version 2");
  // Not an EXR (a PNG, a missing file): another reader's business.
  small_image(dir, "small.png");
  CHECK(exr_header_refusal(dir.file("small.png")).empty());
  CHECK(exr_header_refusal(dir.file("missing.exr")).empty());
}

TEST_CASE("a forged EXR attribute size is one line naming the file and the attribute in every front end",
          "[hostile][cli][textures]") {
  testing::TempDir dir;
  const std::string exr = small_exr(dir, "small.exr");
  const size_t at = capdate_size_at(exr);
  dir.write("big.exr", with_size(exr, at, 1000000000));
  // The same bytes under a PNG's name: OpenImageIO tries the EXR reader by content.
  dir.write("big-exr.png", with_size(exr, at, 1000000000));
  const std::string refusal = capdate_refusal(exr, at);
  dir.write("scene.json", R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "up": [0, 1, 0],
    "fov_y": 60, "width": 16, "height": 16}, "objects": [{"mesh": "quad.obj"}],
    "lights": [{"type": "directional", "direction": [0, 0, -1], "color": [1, 1, 1]}]})");
  dir.write("quad.obj", "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                        "usemtl tex\nf 1/1 2/2 3/3 4/4\n");
  const std::string scene = dir.file("scene.json"), out = dir.file("x.exr");
  // The valid map renders: the walk accepts what OpenImageIO writes.
  dir.write("quad.mtl", "newmtl tex\nKd 0.8 0.8 0.8\nmap_Kd small.exr\n");
  const auto ok = testing::run_shadecast("render " + scene + " -o " + out + " --quiet", dir);
  INFO(ok.output);
  REQUIRE(ok.exit_code == 0);
  std::filesystem::remove(out);
  for (const char* map : {"big.exr", "big-exr.png"}) {
    INFO(map);
    dir.write("quad.mtl", fmt::format("newmtl tex\nKd 0.8 0.8 0.8\nmap_Kd {}\n", map));
    const auto r = testing::run_shadecast("render " + scene + " -o " + out + " --quiet", dir);
    INFO(r.output);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Contains(std::string(map) + "\" cannot be decoded: " + refusal));
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(out));
  }
  // validate --image and assemble read an EXR in the core (io/exr_file).
  dir.write("quad.mtl", "newmtl tex\nKd 0.8 0.8 0.8\n");
  const auto v = testing::run_shadecast("validate " + scene + " --image " + dir.file("big.exr"), dir);
  INFO(v.output);
  CHECK(v.exit_code == 1);
  CHECK_THAT(v.output, Contains(dir.file("big.exr") + ": " + refusal));
  const auto a = testing::run_shadecast(
      "assemble " + dir.file("big.exr") + " " + dir.file("small.exr") + " -o " + dir.file("full.exr"), dir);
  INFO(a.output);
  CHECK(a.exit_code == 1);
  CHECK_THAT(a.output, Contains(dir.file("big.exr") + ": " + refusal));
  CHECK(std::count(a.output.begin(), a.output.end(), '\n') == 1);
  CHECK_FALSE(std::filesystem::exists(dir.file("full.exr")));
  // --skip-existing reads the existing frame's provenance: a forged one is not the frame,
  // so it is rendered again, and the reason names the attribute.
  dir.write("x.exr", with_size(exr, at, 1000000000));
  const auto s = testing::run_shadecast("render " + scene + " -o " + out + " --skip-existing", dir);
  INFO(s.output);
  CHECK(s.exit_code == 0);
  CHECK_THAT(s.output, Contains(refusal));
  CHECK(exr_header_refusal(out).empty());
}

TEST_CASE("more threads than TBB runs at once: the arenas take its limit and TBB says nothing",
          "[hostile][threads]") {
  const int automatic = tbb::task_arena::automatic;  // a copy: Catch takes its operands by reference
  CHECK(arena_threads(0) == automatic);
  CHECK(arena_threads(1) == 1);
  CHECK(arena_threads(4096) == arena_thread_limit());
  CHECK(arena_thread_limit() == int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
  // TBB prints its "TBB Warning: The number of workers is currently limited to ..." once
  // per process (each test case runs in its own, under ctest): fd 2 is read back here.
  testing::TempDir dir;
  dir.write("quad.obj", "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n");
  const std::string err = dir.file("stderr.txt");
  std::fflush(stderr);
  const int saved = ::dup(2);
  const int file = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  REQUIRE(saved >= 0);
  REQUIRE(file >= 0);
  ::dup2(file, 2);
  ::close(file);
  size_t lit = 0;
  {
    ObjOptions options;
    options.threads = 4096;
    options.chunk_bytes = 16;  // some chunks to parse in parallel
    const Mesh mesh = load_obj(dir.file("quad.obj"), options);
    const Scene scene = prepare_scene(parse_scene(R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0],
      "up": [0, 1, 0], "fov_y": 60, "width": 16, "height": 16}, "objects": [{"mesh": "quad.obj"}],
      "lights": [{"type": "directional", "direction": [0, 0, -1], "color": [1, 1, 1]}]})", dir.file("s.json")));
    const Accel accel(scene);
    RenderSettings s = scene.settings;
    s.threads = 4096;
    const Framebuffer fb = render(scene, accel, s);
    for (size_t i = 0; i < fb.pixels(); ++i) lit += fb.rgba[4 * i] > 0;
    CHECK(mesh.triangles.size() == 2);
  }
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  CHECK(lit > 0);
  std::ifstream in(err);
  const std::string said((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK_THAT(said, !Contains("TBB Warning"));
}
