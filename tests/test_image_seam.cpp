// SPDX-License-Identifier: Apache-2.0
// The image seam (issue 21): the core turns a frame into a plain Image (io/frame_image.h)
// and writes EXR (OpenEXR) and PNG (libpng) itself; OpenImageIO is loaded only by the
// commands that need it. The new writers are checked against the OpenImageIO path they
// replace, written here as it was (every channel, bit for bit), against aov_table and
// docs/output.md, and by what the dynamic loader reports a process has loaded.
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include "helpers.h"
#include "base/atomic_file.h"
#include "shadecast/base/error.h"
#include "io/band_assembly.h"
#include "io/exr_file.h"
#include "io/frame_image.h"
#include "io/image_files.h"
#include "io/image_formats.h"
#include "io/png_file.h"
#include "scene/mesh_generator.h"
#include "scene/scene_loader.h"
#include "trace/accel.h"
#include "trace/render.h"

using namespace shadecast;
using Catch::Matchers::Contains;

namespace {

AovSet all_aovs() {
  AovSet a;
  for (const AovInfo& info : aov_table) a.*info.flag = true;
  return a;
}

const char* scene_text = R"({
  "camera": {"position": [0, 0.4, 4], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 61, "height": 37},
  "supersample": 2, "ambient": [0.1, 0.05, 0.2], "background": [0.3, 0.2, 0.1],
  "objects": [{"mesh": "s.obj", "material": {"kd": [0.6, 0.4, 0.3], "ks": [0.5, 0.5, 0.5], "ns": 30}},
              {"sphere": {"center": [1.2, 0, -0.5], "radius": 0.4}}],
  "lights": [{"type": "point", "name": "key", "position": [2, 2, 3], "color": [1.4, 0.9, 0.8]},
             {"type": "spot", "name": "rim", "position": [-2, 2, 0], "direction": [1, -1, 0], "cutoff_deg": 40,
              "exponent": 4, "color": [0.8, 0.8, 1.0]}]
})";

// A frame with every AOV, 61 x 37 (no row a multiple of 4 values), lit above 1 in places.
Framebuffer render_all(const testing::TempDir& dir, AovSet aovs = all_aovs()) {
  write_obj(make_uv_sphere(200, 1.0f), dir.file("s.obj"), true);
  const Scene scene = prepare_scene(parse_scene(scene_text, dir.file("scene.json")));
  const Accel accel(scene);
  RenderSettings s = scene.settings;
  s.aovs = aovs;
  return render(scene, accel, s);
}

// The EXR writer this issue replaced (OpenImageIO's, as io/image_io.cpp wrote it until
// then): the same channels, types, compression and attributes, in an ImageSpec.
void write_exr_with_oiio(const std::string& path, const Image& image) {
  OIIO::ImageSpec spec(image.width, image.height, int(image.channels.size()), OIIO::TypeDesc::FLOAT);
  spec.x = image.x0;
  spec.y = image.y0;
  spec.full_x = spec.full_y = 0;
  spec.full_width = image.full_width;
  spec.full_height = image.full_height;
  spec.channelnames.clear();
  for (const ImageChannel& c : image.channels) {
    spec.channelnames.push_back(c.name);
    spec.channelformats.push_back(c.type == ChannelType::uint32 ? OIIO::TypeDesc::UINT32 : OIIO::TypeDesc::FLOAT);
  }
  spec.attribute("compression", image.compression);
  for (const ImageAttribute& a : image.attributes) spec.attribute(a.name, a.value);
  auto out = OIIO::ImageOutput::create(path);
  REQUIRE(out);
  REQUIRE(out->open(path, spec));
  REQUIRE(out->write_image(OIIO::TypeDesc::UNKNOWN, image.words.data()));
  REQUIRE(out->close());
}

// A file decoded by OpenImageIO: each channel's 32-bit words by name, and its attributes.
struct Decoded {
  std::map<std::string, std::vector<uint32_t>> channels;
  std::map<std::string, std::string> attributes;  // shadecast:*
  std::string compression;
  int x = 0, y = 0, width = 0, height = 0, full_width = 0, full_height = 0;
};

Decoded decode_with_oiio(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  REQUIRE(in);
  const OIIO::ImageSpec spec = in->spec();
  Decoded d{{}, {}, spec.get_string_attribute("compression"), spec.x, spec.y, spec.width, spec.height,
            spec.full_width, spec.full_height};
  const size_t nc = size_t(spec.nchannels), n = size_t(spec.width) * size_t(spec.height);
  std::vector<uint32_t> words(n * nc);
  REQUIRE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UNKNOWN, words.data()));
  for (size_t c = 0; c < nc; ++c) {
    std::vector<uint32_t>& v = d.channels[spec.channelnames[c]];
    for (size_t i = 0; i < n; ++i) v.push_back(words[i * nc + c]);
  }
  for (const OIIO::ParamValue& p : spec.extra_attribs)
    if (p.name().string().starts_with("shadecast:")) d.attributes[p.name().string()] = p.get_string();
  return d;
}

// A PNG's 8-bit RGB as OpenImageIO decodes it.
std::vector<uint8_t> png_codes(const std::string& path, int& width, int& height) {
  auto in = OIIO::ImageInput::open(path);
  REQUIRE(in);
  width = in->spec().width;
  height = in->spec().height;
  REQUIRE(in->spec().nchannels == 3);
  std::vector<uint8_t> px(size_t(width) * size_t(height) * 3);
  REQUIRE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data()));
  return px;
}

float as_float(uint32_t w) {
  float f;
  std::memcpy(&f, &w, sizeof f);
  return f;
}

// A one-triangle scene of w x h pixels in `dir`; its path.
std::string triangle_scene(const testing::TempDir& dir, int w, int h) {
  dir.write("tri.obj", "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n");
  return dir.write("s.json", fmt::format(R"({{
    "camera": {{"position": [0, 0, 4], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": {}, "height": {}}},
    "objects": [{{"mesh": "tri.obj"}}], "lights": [{{"type": "point", "position": [2, 2, 4], "color": [1, 1, 1]}}]}})",
                                         w, h));
}

// What the dynamic loader says a shell command loaded (LD_DEBUG=files), one line each.
std::string loaded_files(const std::string& command, const testing::TempDir& dir) {
  const std::string log = dir.file("ld.log");
  const int status = std::system(("LD_DEBUG=files LD_DEBUG_OUTPUT=" + log + " " + command + " >/dev/null 2>&1").c_str());
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
  std::string all;
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    if (e.path().filename().string().starts_with("ld.log")) {
      std::ifstream in(e.path());
      all += std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      std::filesystem::remove(e.path());
    }
  return all;
}

}  // namespace

TEST_CASE("aov_table is docs/output.md's channel table, row for row", "[image][aovs]") {
  std::ifstream doc(std::string(SHADECAST_SOURCE_DIR) + "/docs/output.md");
  REQUIRE(doc);
  // | `name` | `channels` | type | value |
  const std::regex row(R"(^\| `([a-z]+)` \| `([^`]+)`( per light)? \| (float|uint32) \|)");
  std::vector<std::array<std::string, 3>> rows;
  for (std::string line; std::getline(doc, line);)
    if (std::smatch m; std::regex_search(line, m, row)) rows.push_back({m[1], m[2], m[4]});
  REQUIRE(rows.size() == aov_table.size());
  for (size_t k = 0; k < aov_table.size(); ++k) {
    const AovInfo& info = aov_table[k];
    INFO(info.name);
    std::string channels;
    const std::string base = info.kind == AovKind::lights ? std::string(info.channel) + ".NAME" : info.channel;
    for (int c = 0; c < info.components; ++c) channels += (c ? " " : "") + base + component_suffix(info, c);
    CHECK(rows[k][0] == info.name);
    CHECK(rows[k][1] == channels);
    CHECK(rows[k][2] == (info.type == ChannelType::uint32 ? "uint32" : "float"));
  }
}

TEST_CASE("Framebuffer::bytes_for is what the framebuffer allocates, for every AOV set", "[image][aovs]") {
  const std::vector<std::string> lights = {"a", "b", "c"};
  for (unsigned mask = 0; mask < (1u << aov_table.size()); ++mask) {
    AovSet a;
    for (size_t k = 0; k < aov_table.size(); ++k) a.*aov_table[k].flag = (mask >> k) & 1;
    const Framebuffer fb(7, 5, a, lights);
    // Counted from the arrays themselves, not from the table.
    const size_t held = fb.rgba.size() * sizeof(float) + fb.z.size() * sizeof(float) + fb.normal.size() * sizeof(Vec3) +
                        fb.position.size() * sizeof(Vec3) + fb.id.size() * sizeof(uint32_t) +
                        fb.face.size() * sizeof(uint32_t) + fb.uv.size() * sizeof(float) +
                        fb.layers.size() * sizeof(Rgb);
    INFO(to_string(a));
    CHECK(Framebuffer::bytes_for(7, 5, a, lights.size()) == held);
  }
}

TEST_CASE("frame_image names the channels as shadecast always has, and keeps the framebuffer's bits", "[image]") {
  testing::TempDir dir;
  const Framebuffer fb = render_all(dir);
  const Image image = frame_image(fb, {{"shadecast:x", "y"}}, "zip");
  std::vector<std::string> names;
  for (const ImageChannel& c : image.channels) names.push_back(c.name);
  const std::vector<std::string> expected = {
      "R", "G", "B", "A", "Z", "N.X", "N.Y", "N.Z", "P.X", "P.Y", "P.Z", "id", "face", "uv.U", "uv.V",
      "ambient.R", "ambient.G", "ambient.B", "diffuse.R", "diffuse.G", "diffuse.B",
      "specular.R", "specular.G", "specular.B", "light.key.R", "light.key.G", "light.key.B",
      "light.rim.R", "light.rim.G", "light.rim.B"};
  CHECK(names == expected);
  for (const ImageChannel& c : image.channels)
    CHECK((c.type == ChannelType::uint32) == (c.name == "id" || c.name == "face"));
  CHECK(image.compression == "zip");
  CHECK(image.attributes == ImageMetadata{{"shadecast:x", "y"}});
  // Every value of one covered pixel, channel by channel, from the framebuffer's arrays.
  size_t px = 0;
  while (fb.rgba[4 * px + 3] < 1 || fb.id[px] == Framebuffer::miss_id) ++px;
  const uint32_t* w = &image.words[px * names.size()];
  const size_t L = fb.layer_set.count();
  const float floats[] = {fb.rgba[4 * px], fb.rgba[4 * px + 1], fb.rgba[4 * px + 2], fb.rgba[4 * px + 3], fb.z[px],
                          fb.normal[px].x, fb.normal[px].y, fb.normal[px].z, fb.position[px].x, fb.position[px].y,
                          fb.position[px].z};
  for (size_t c = 0; c < 11; ++c) CHECK(as_float(w[c]) == floats[c]);
  CHECK(w[11] == fb.id[px]);
  CHECK(w[12] == fb.face[px]);
  CHECK(as_float(w[13]) == fb.uv[2 * px]);
  CHECK(as_float(w[14]) == fb.uv[2 * px + 1]);
  for (size_t l = 0; l < L; ++l) {
    CHECK(as_float(w[15 + 3 * l]) == fb.layers[px * L + l].r);
    CHECK(as_float(w[16 + 3 * l]) == fb.layers[px * L + l].g);
    CHECK(as_float(w[17 + 3 * l]) == fb.layers[px * L + l].b);
  }
  // A crop keeps its place in the display window.
  Framebuffer crop(5, 3, AovSet{});
  crop.x0 = 2, crop.y0 = 4, crop.full_width = 20, crop.full_height = 10;
  const Image c = frame_image(crop);
  CHECK((c.x0 == 2 && c.y0 == 4 && c.width == 5 && c.height == 3 && c.full_width == 20 && c.full_height == 10));
}

TEST_CASE("the core's EXR writer gives every channel the bits OpenImageIO's writer gave it", "[image][exr]") {
  testing::TempDir dir;
  const Framebuffer fb = render_all(dir);
  const ImageMetadata attributes = {{"shadecast:version", "0.1.0"}, {"shadecast:settings", "aov=z,n shading=phong"}};
  for (const std::string& compression : exr_compressions()) {
    INFO(compression);
    Image image = frame_image(fb, attributes, compression);
    const std::string ours = dir.file("ours-" + compression + ".exr"), theirs = dir.file("oiio-" + compression + ".exr");
    write_exr(ours, image);
    write_exr_with_oiio(theirs, image);
    const Decoded a = decode_with_oiio(ours), b = decode_with_oiio(theirs);
    CHECK(a.compression == compression);
    CHECK(a.compression == b.compression);
    CHECK(a.attributes == b.attributes);
    CHECK(a.attributes.size() == 2);
    REQUIRE(a.channels.size() == image.channels.size());
    for (const auto& [name, words] : b.channels) {
      INFO(name);
      REQUIRE(a.channels.count(name) == 1);
      CHECK(a.channels.at(name) == words);
    }
    // And the core reads its own file back to the same words, channel by channel.
    const Image back = read_exr(ours, true);
    CHECK(back.compression == compression);
    CHECK(back.attributes.size() == attributes.size());
    for (const ImageChannel& c : image.channels) {
      const int k = back.channel_index(c.name), j = image.channel_index(c.name);
      REQUIRE(k >= 0);
      CHECK(back.channels[size_t(k)].type == c.type);
      size_t differ = 0;
      for (size_t i = 0; i < image.pixels(); ++i)
        differ += back.words[i * back.channels.size() + size_t(k)] != image.words[i * image.channels.size() + size_t(j)];
      CHECK(differ == 0);
    }
  }
}

TEST_CASE("a band's EXR keeps its data window, read by OpenImageIO and by the core", "[image][exr]") {
  testing::TempDir dir;
  Framebuffer band(9, 4, AovSet{});
  band.x0 = 0, band.y0 = 6, band.full_width = 9, band.full_height = 13;
  for (size_t i = 0; i < band.rgba.size(); ++i) band.rgba[i] = float(i) * 0.25f;
  write_exr(dir.file("band.exr"), frame_image(band));
  const Decoded d = decode_with_oiio(dir.file("band.exr"));
  CHECK((d.x == 0 && d.y == 6 && d.width == 9 && d.height == 4 && d.full_width == 9 && d.full_height == 13));
  CHECK(as_float(d.channels.at("G")[5]) == float(4 * 5 + 1) * 0.25f);
  const Image back = read_exr(dir.file("band.exr"), true);
  CHECK((back.y0 == 6 && back.height == 4 && back.full_height == 13));
}

TEST_CASE("the core's PNG preview has the codes OpenImageIO's quantisation gave it", "[image][png]") {
  testing::TempDir dir;
  const Framebuffer fb = render_all(dir, AovSet{});
  // The replaced path: sRGB-encoded floats handed to OpenImageIO's PNG writer, which
  // quantised them to the file's 8 bits.
  std::vector<float> encoded(fb.pixels() * 3);
  for (size_t i = 0; i < fb.pixels(); ++i)
    for (size_t c = 0; c < 3; ++c) encoded[3 * i + c] = srgb_encode(fb.rgba[4 * i + c]);
  const std::string theirs = dir.file("oiio.png"), ours = dir.file("ours.png");
  {
    auto out = OIIO::ImageOutput::create(theirs);
    REQUIRE(out);
    REQUIRE(out->open(theirs, OIIO::ImageSpec(fb.width, fb.height, 3, OIIO::TypeDesc::UINT8)));
    REQUIRE(out->write_image(OIIO::TypeDesc::FLOAT, encoded.data()));
    REQUIRE(out->close());
  }
  write_png(ours, preview_image(frame_image(fb)));
  int w1, h1, w2, h2;
  const std::vector<uint8_t> a = png_codes(ours, w1, h1), b = png_codes(theirs, w2, h2);
  CHECK((w1 == fb.width && h1 == fb.height && w2 == w1 && h2 == h1));
  CHECK(a == b);
  // The frame has codes across the range, saturated ones included, so the comparison
  // covers the curve's two pieces and the clamp.
  const std::set<uint8_t> codes(a.begin(), a.end());
  CHECK(codes.size() > 100);
  CHECK(codes.count(255) == 1);
}

TEST_CASE("srgb8 rounds as IEC 61966-2-1 says, computed in double", "[image][png]") {
  for (int k = 0; k <= 4096; ++k) {
    const float v = float(k) / 4096.0f;
    const double x = v, e = x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1 / 2.4) - 0.055;
    const double code = e * 255.0;
    // Within float rounding of the double code, the nearest integer; exact halves aside.
    if (std::fabs(code - std::floor(code) - 0.5) < 1e-3) continue;
    INFO(v);
    CHECK(int(srgb8(v)) == int(std::lround(code)));
  }
  CHECK(srgb8(-1.0f) == 0);
  CHECK(srgb8(7.0f) == 255);
  CHECK(srgb8(std::nanf("")) == 0);
}

TEST_CASE("render to EXR and PNG never loads OpenImageIO; a JPEG does", "[image][plugin]") {
  testing::TempDir dir;
  const std::string scene = triangle_scene(dir, 16, 12);
  const std::string bin = SHADECAST_BIN;
  const auto plugin_loaded = [](const std::string& log) {
    return log.find("libOpenImageIO") != std::string::npos || log.find("libshadecast-images") != std::string::npos;
  };
  // Positive control first: the loader's log names the plugin when a JPEG is written.
  CHECK(plugin_loaded(loaded_files(bin + " render " + scene + " -o " + dir.file("x.jpg") + " --quiet", dir)));
  for (const std::string& args :
       {"render " + scene + " -o " + dir.file("x.exr") + " --preview " + dir.file("x.png") + " --quiet",
        "render " + scene + " -o " + dir.file("only.png") + " --quiet",
        "render " + scene + " -o " + dir.file("t0.exr") + " --tile 0/2 --quiet",
        "render " + scene + " -o " + dir.file("t1.exr") + " --tile 1/2 --quiet",
        "assemble " + dir.file("t0.exr") + " " + dir.file("t1.exr") + " -o " + dir.file("whole.exr"),
        "info " + scene,
        "render " + scene + " -o " + dir.file("x.exr") + " --skip-existing --quiet",
        "validate " + scene + " --image " + dir.file("x.exr")}) {
    INFO(args);
    CHECK_FALSE(plugin_loaded(loaded_files(bin + " " + args, dir)));
  }
  const auto stats = testing::run_shadecast("render " + scene + " -o " + dir.file("y.exr") + " --stats", dir);
  CHECK_THAT(stats.output, Contains("image plugin  not loaded"));
  const auto jpeg = testing::run_shadecast("render " + scene + " -o " + dir.file("y.jpg") + " --stats", dir);
  CHECK_THAT(jpeg.output, Contains("image plugin  loaded"));
}

TEST_CASE("render --skip-existing renders again a cut, resized or channel-dropped frame", "[image][farm]") {
  testing::TempDir dir;
  const std::string scene = triangle_scene(dir, 64, 48);
  const std::string out = dir.file("f.exr"), cmd = "render " + scene + " -o " + out + " --aov z --skip-existing";
  REQUIRE(testing::run_shadecast(cmd, dir).exit_code == 0);
  const Image good = read_exr(out, true);
  REQUIRE(good.channel_index("Z") >= 0);
  const auto again = [&] { return testing::run_shadecast(cmd, dir).output; };
  CHECK_THAT(again(), Contains("skipped"));

  // Cut to 60%, its header intact.
  std::filesystem::resize_file(out, std::filesystem::file_size(out) * 6 / 10);
  CHECK_THAT(again(), Contains("rendering " + out + " again") && Contains("cannot be read"));
  // Resized (a smaller display and data window), the provenance attributes kept.
  Image small = good;
  small.width = small.full_width = 32;
  small.height = small.full_height = 24;
  small.words.resize(small.pixels() * small.channels.size());
  write_exr(out, small);
  CHECK_THAT(again(), Contains("again: it holds [0, 32) x [0, 24) of 32 x 24"));
  // The Z channel dropped.
  Image no_z = good;
  const size_t z = size_t(no_z.channel_index("Z")), nc = no_z.channels.size();
  std::vector<uint32_t> words;
  for (size_t i = 0; i < no_z.words.size(); ++i)
    if (i % nc != z) words.push_back(no_z.words[i]);
  no_z.words = words;
  no_z.channels.erase(no_z.channels.begin() + ptrdiff_t(z));
  write_exr(out, no_z);
  CHECK_THAT(again(), Contains("again: its channels are not the ones --aov z makes"));
  CHECK_THAT(again(), Contains("skipped"));  // and the frame made again is kept
}

TEST_CASE("a file is handed to a reader only when its magic number says it is that format", "[image][hostile]") {
  testing::TempDir dir;
  const std::string zeros(1 << 16, '\0');
  for (const char* name : {"zeros.exr", "zeros.png", "zeros.tif"}) {
    const std::string path = dir.write(name, zeros);
    INFO(name);
    CHECK_THROWS_WITH(read_image_file(path), Contains(path) && Contains("magic number"));
  }
  CHECK_THROWS_WITH(read_exr(dir.write("z.exr", zeros), false), Contains("not an OpenEXR image"));
  // A PNG named .exr is read by its content: the plugin's PNG reader.
  Framebuffer fb(4, 2, AovSet{});
  write_png(dir.file("p.exr.png"), preview_image(frame_image(fb)));
  std::filesystem::rename(dir.file("p.exr.png"), dir.file("p.exr"));
  CHECK(read_image_file(dir.file("p.exr")).format == "png");
}

TEST_CASE("assemble refuses a forged band split before allocating from it", "[image][hostile]") {
  Image part;
  part.full_width = part.width = 8;
  part.full_height = part.height = 4;
  part.channels = {{"R", ChannelType::float32}};
  part.attributes = {{"shadecast:tile", "0/2147483647"}};
  CHECK_THROWS_WITH(check_bands({part}, {"p0.exr"}),
                    Contains("p0.exr") && Contains("more bands than the frame's 4 rows"));
}

namespace {
// A frame-like image written whole: float R, G, B, A with smooth gradients and noise in
// the low bits (so zip and piz have work to do) and a uint32 id channel, 5 MB.
Image large_image(const std::string& compression) {
  Image im;
  im.full_width = im.width = 640;
  im.full_height = im.height = 400;
  im.compression = compression;
  im.channels = {{"A", ChannelType::float32}, {"B", ChannelType::float32}, {"G", ChannelType::float32},
                 {"R", ChannelType::float32}, {"id", ChannelType::uint32}};
  im.attributes = {{"shadecast:version", "0.1.0"}};
  uint32_t noise = 12345;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      for (size_t c = 0; c < im.channels.size(); ++c) {
        noise = noise * 1664525u + 1013904223u;
        float v = float(x + 2 * y + int(c)) / 1440.0f;
        uint32_t w;
        std::memcpy(&w, &v, 4);
        im.words.push_back(c == 4 ? uint32_t(x / 8 + y / 8 * 80) : (w & ~0xffu) | (noise >> 24));
      }
  return im;
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
}  // namespace

TEST_CASE("the EXR writer hands the checked file a few large pieces, the bytes OpenEXR's own file writer gives",
          "[image][exr][writes]") {
  testing::TempDir dir;
  for (const std::string& compression : exr_compressions()) {
    INFO(compression);
    const Image image = large_image(compression);
    const std::string ours = dir.file("ours-" + compression + ".exr"), ref = dir.file("ref-" + compression + ".exr");
    const size_t before = checked_file_system_writes();
    write_exr(ours, image);
    const size_t writes = checked_file_system_writes() - before;
    const size_t size = std::filesystem::file_size(ours);
    // One write a CheckedFile::write_piece, the line offset table written back, and the
    // piece the table's write cut: OpenEXR itself made about 1,200 pieces (3 a chunk).
    CHECK(writes <= size / CheckedFile::write_piece + 3);

    // OpenEXR's own writer (its std::ofstream, every piece at its place) on the same
    // header and pixels: the same bytes, so gathering changed nothing on disk.
    const Imf::Header header = Imf::InputFile(ours.c_str()).header();
    {
      Imf::OutputFile out(ref.c_str(), header);
      Imf::FrameBuffer fb;
      const size_t stride = image.channels.size() * 4;
      for (size_t c = 0; c < image.channels.size(); ++c)
        fb.insert(image.channels[c].name,
                  Imf::Slice(image.channels[c].type == ChannelType::uint32 ? Imf::UINT : Imf::FLOAT,
                             reinterpret_cast<char*>(const_cast<uint32_t*>(image.words.data() + c)), stride,
                             stride * size_t(image.width)));
      out.setFrameBuffer(fb);
      out.writePixels(image.height);
    }
    CHECK(file_bytes(ours) == file_bytes(ref));

    // And OpenEXR reads every channel back bit for bit.
    Imf::InputFile in(ours.c_str());
    std::vector<uint32_t> back(image.words.size(), 0xdeadbeef);
    Imf::FrameBuffer fb;
    const size_t stride = image.channels.size() * 4;
    for (size_t c = 0; c < image.channels.size(); ++c)
      fb.insert(image.channels[c].name,
                Imf::Slice(image.channels[c].type == ChannelType::uint32 ? Imf::UINT : Imf::FLOAT,
                           reinterpret_cast<char*>(back.data() + c), stride, stride * size_t(image.width)));
    in.setFrameBuffer(fb);
    in.readPixels(0, image.height - 1);
    CHECK(std::memcmp(back.data(), image.words.data(), back.size() * 4) == 0);
  }
}

TEST_CASE("a frame written from its own arrays is the file its interleaved words give, byte for byte",
          "[image][exr][writes]") {
  testing::TempDir dir;
  const Framebuffer fb = render_all(dir);
  const ImageMetadata attributes = {{"shadecast:version", "0.1.0"}};
  for (const std::string& compression : exr_compressions()) {
    INFO(compression);
    // frame_image interleaves the words with its own loop; frame_view hands OpenEXR the
    // framebuffer's arrays with their strides (RGBA 4, N 3, uv 2, the layers 3L words).
    const std::string copied = dir.file("copied-" + compression + ".exr"), viewed = dir.file("viewed-" + compression + ".exr");
    write_exr(copied, frame_image(fb, attributes, compression));
    write_exr(viewed, frame_view(fb, attributes, compression));
    CHECK(file_bytes(viewed) == file_bytes(copied));
    CHECK(file_bytes(viewed).size() > fb.pixels() * (compression == "none" ? 30 * 4 : 1));
  }
  // A band in its display window, and the PNG preview from either.
  Framebuffer band(9, 4, AovSet{});
  band.x0 = 3, band.y0 = 6, band.full_width = 17, band.full_height = 13;
  for (size_t i = 0; i < band.rgba.size(); ++i) band.rgba[i] = float(i % 13) * 0.125f - 0.25f;
  write_exr(dir.file("band-copied.exr"), frame_image(band));
  write_exr(dir.file("band-viewed.exr"), frame_view(band));
  CHECK(file_bytes(dir.file("band-viewed.exr")) == file_bytes(dir.file("band-copied.exr")));
  const Image back = read_exr(dir.file("band-viewed.exr"), true);
  CHECK((back.x0 == 3 && back.y0 == 6 && back.width == 9 && back.height == 4));
  const int g = back.channel_index("G");  // (the file's channels are in name order)
  REQUIRE(g >= 0);
  CHECK(as_float(back.words[4 * 5 + size_t(g)]) == band.rgba[4 * 5 + 1]);
  for (double ev : {0.0, 1.5}) {
    const PreviewImage a = preview_image(frame_view(band), ev), b = preview_image(frame_image(band), ev);
    CHECK(a.rgb == b.rgb);
    CHECK(a.rgb[3 * 5 + 1] == srgb8(Exposure(ev)(band.rgba[4 * 5 + 1])));
  }
}

TEST_CASE("the PNG writer hands the checked file the whole preview in one piece", "[image][png][writes]") {
  testing::TempDir dir;
  PreviewImage p;
  p.width = 640;
  p.height = 400;
  uint32_t noise = 1;
  for (int i = 0; i < p.width * p.height * 3; ++i) p.rgb.push_back(uint8_t((noise = noise * 1664525u + 1013904223u) >> 24));
  const size_t before = checked_file_system_writes();
  write_png(dir.file("p.png"), p);
  const size_t writes = checked_file_system_writes() - before;
  REQUIRE(std::filesystem::file_size(dir.file("p.png")) > 700000);  // noise: libpng made ~95 IDAT chunks
  CHECK(writes == 1);
}
