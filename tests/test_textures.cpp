// SPDX-License-Identifier: Apache-2.0
// Texture maps (docs/model.md, "Textures"): the MTL's map statements and their options,
// `vt` carried per corner only where a material has a map, the float64 reference texel
// (bilinear, periodic wrap, sRGB decode) against the OpenImageIO sampler, and the shaded
// value at chosen pixels of a textured quad in every shading mode, computed here from
// the camera's formula, the texel reference and the equation with textures.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <random>

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include "helpers.h"
#include "scene/mesh_loader.h"
#include "scene/mtl_reader.h"
#include "scene/normals.h"
#include "scene/scene.h"
#include "scene/scene_loader.h"
#include "scene/texture_plugin.h"
#include "textures/mipmap.h"
#include "textures/texture_system_sampler.h"
#include "trace/accel.h"
#include "trace/render.h"
#include "trace/surface.h"

using namespace shadecast;
using Catch::Contains;

namespace {

// The tests link the OpenImageIO implementation directly (texture_plugin.h).
const bool registered = (use_texture_opener(&open_oiio_textures), true);

// An 8-bit sRGB texture of w x h random texels, rows from the top.
struct Texture8 {
  int w, h;
  std::vector<unsigned char> rgb;
};
Texture8 random_texture(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  Texture8 t{w, h, std::vector<unsigned char>(size_t(w * h * 3))};
  for (unsigned char& c : t.rgb) c = static_cast<unsigned char>(rng() % 256);
  return t;
}
void write_png(const std::string& path, const Texture8& t) {
  auto out = OIIO::ImageOutput::create(path);
  REQUIRE(out);
  REQUIRE(out->open(path, OIIO::ImageSpec(t.w, t.h, 3, OIIO::TypeDesc::UINT8)));
  REQUIRE(out->write_image(OIIO::TypeDesc::UINT8, t.rgb.data()));
  out->close();
}

// `t` written as the PNG tex.png in `dir` and opened as one map_Kd through OpenImageIO.
OpenedTextures opened_map(const testing::TempDir& dir, const Texture8& t) {
  write_png(dir.file("tex.png"), t);
  OpenedTextures opened = open_oiio_textures({{dir.file("tex.png"), "m.mtl", 1, "map_Kd"}});
  REQUIRE(opened.failures.empty());
  return opened;
}

// A float RGB EXR of w x h texels (linear: no decode), rows from the top.
void write_exr(const std::string& path, int w, int h, const std::vector<float>& rgb) {
  auto out = OIIO::ImageOutput::create(path);
  REQUIRE(out);
  REQUIRE(out->open(path, OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT)));
  REQUIRE(out->write_image(OIIO::TypeDesc::FLOAT, rgb.data()));
  out->close();
}

// The reference texel lookup, in double from the definitions: a texel's sRGB value
// c = byte / 255 decoded as c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055)^2.4;
// texel (i, j)'s centre at ((i + 0.5) / w, (j + 0.5) / h); bilinear between the four
// texels around (s w - 0.5, t h - 0.5), indices wrapped periodically (or clamped).
double decode(unsigned char b) {
  const double c = b / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
// The decoded texels in double, and a level halved by the 2 x 2 box mean (even sizes).
struct TexelsD {
  int w, h;
  std::vector<double> rgb;
};
TexelsD decoded(const Texture8& t) {
  TexelsD d{t.w, t.h, {}};
  for (unsigned char b : t.rgb) d.rgb.push_back(decode(b));
  return d;
}
TexelsD halved(const TexelsD& up) {
  TexelsD d{up.w / 2, up.h / 2, std::vector<double>(size_t(up.w / 2 * up.h / 2 * 3))};
  auto at = [&](int x, int y, int c) { return up.rgb[size_t((y * up.w + x) * 3 + c)]; };
  for (int y = 0; y < d.h; ++y)
    for (int x = 0; x < d.w; ++x)
      for (int c = 0; c < 3; ++c)
        d.rgb[size_t((y * d.w + x) * 3 + c)] =
            (at(2 * x, 2 * y, c) + at(2 * x + 1, 2 * y, c) + at(2 * x, 2 * y + 1, c) + at(2 * x + 1, 2 * y + 1, c)) / 4;
  return d;
}
std::array<double, 3> reference_bilinear(const TexelsD& t, double s, double tt, bool clamp = false) {
  const double x = s * t.w - 0.5, y = tt * t.h - 0.5;
  const double x0 = std::floor(x), y0 = std::floor(y), fx = x - x0, fy = y - y0;
  auto index = [&](double i, int n) {
    const long k = long(i);
    return clamp ? std::clamp<long>(k, 0, n - 1) : ((k % n) + n) % n;
  };
  std::array<double, 3> out{};
  for (int c = 0; c < 3; ++c) {
    auto at = [&](double i, double j) { return t.rgb[size_t((index(j, t.h) * t.w + index(i, t.w)) * 3 + c)]; };
    out[c] = (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) + fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
  }
  return out;
}
std::array<double, 3> reference_texel(const Texture8& t, double s, double tt, bool clamp = false) {
  return reference_bilinear(decoded(t), s, tt, clamp);
}

// A quad in z = 0 from (-1, -1) to (1, 1) with (u, v) = ((x + 1) / 2, (y + 1) / 2),
// one OBJ face, its MTL mapping `tex.png` with `options`.
void write_quad(const testing::TempDir& dir, const std::string& options, const std::string& more_mtl = "") {
  dir.write("quad.obj",
            "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
            "usemtl tex\nf 1/1 2/2 3/3 4/4\n");
  dir.write("quad.mtl", "newmtl tex\nKa 0.2 0.2 0.2\nKd 0.8 0.8 0.8\nKs 0 0 0\nNs 1\nmap_Kd " + options + " tex.png\n" + more_mtl);
}
const char* quad_scene = R"({
  "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 60, "width": 24, "height": 24},
  "ambient": [0.1, 0.1, 0.1],
  "objects": [{"mesh": "quad.obj"}],
  "lights": [{"type": "directional", "direction": [0, 0, -1], "color": [1, 1, 1]}]})";

// Where pixel (x, y)'s centre ray meets the quad, from the spec's camera: eye (0, 0, 3),
// fwd -Z, right +X, up +Y, so the hit is (3 sx, 3 sy, 0).
std::pair<double, double> quad_uv(int x, int y, int size, double fov_deg) {
  const double tan_half = std::tan(fov_deg * 3.14159265358979323846 / 360.0);
  const double sx = (2 * (x + 0.5) / size - 1) * tan_half, sy = (1 - 2 * (y + 0.5) / size) * tan_half;
  return {(3 * sx + 1) / 2, (3 * sy + 1) / 2};
}

}  // namespace

TEST_CASE("map statements: options, quoted and spaced names, backslashes, the MTL's folder", "[textures]") {
  std::vector<std::string> warnings;
  std::vector<TextureFile> files;
  const auto m = parse_mtl("newmtl a\nmap_Kd -clamp on -o 0.5 0.25 -s 2 3 \"my tex.png\"\n"
                           "map_Ka .\\sub\\t.jpg\nmap_Ks -bm 0.5 name with spaces.png\n",
                           "/models/car/car.mtl", warnings, files);
  REQUIRE(m.size() == 1);
  const MaterialMaps& maps = m[0].maps;
  REQUIRE(maps.kd.present());
  CHECK(maps.kd.clamp);
  CHECK(maps.kd.offset[0] == 0.5f);
  CHECK(maps.kd.offset[1] == 0.25f);
  CHECK(maps.kd.scale[0] == 2.0f);
  CHECK(maps.kd.scale[1] == 3.0f);
  CHECK(files[maps.kd.texture].path == "/models/car/my tex.png");
  CHECK(files[maps.kd.texture].line == 2);
  CHECK(files[maps.ka.texture].path == "/models/car/sub/t.jpg");
  CHECK_FALSE(maps.ka.clamp);
  CHECK(files[maps.ks.texture].path == "/models/car/name with spaces.png");
  CHECK(m[0].material.kd == Rgb{0.6f, 0.6f, 0.6f});  // a map_Kd without Kd: tinyobjloader's 0.6
  bool said = false;
  for (const std::string& w : warnings) said = said || w.find("option -bm") != std::string::npos;
  CHECK(said);

  for (auto [text, says] : {std::pair{"newmtl a\nmap_Kd -clamp maybe x.png\n", "m.mtl:2:"},
                            {"newmtl a\nmap_Kd\n", "names no texture file"},
                            {"newmtl a\nmap_Kd -o x.png\n", "`map_Kd -o` value 1 \"x.png\" is not a number"},
                            {"map_Kd x.png\n", "before any `newmtl`"}})
    CHECK_THROWS_WITH(parse_mtl(text, "m.mtl", warnings, files), Contains(says));
}

TEST_CASE("vt is carried per corner only where a material has a map", "[textures]") {
  testing::TempDir dir;
  write_png(dir.file("tex.png"), random_texture(2, 2, 1));
  // Two triangles sharing the edge 2-3, with different `vt` on the shared corners.
  const std::string obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 0.5 0.5\n"
                          "usemtl a\nf 1/1 2/2 3/3\nf 2/4 4/2 3/4\n";
  dir.write("t.obj", obj);
  SECTION("with a map: vertices split by vt, uvs kept") {
    dir.write("m.mtl", "newmtl a\nKd 1 1 1\nmap_Kd tex.png\n");
    const Mesh m = load_obj(dir.file("t.obj"));
    CHECK(m.positions.size() == 6);
    REQUIRE(m.uvs.size() == 6);
    CHECK(m.uvs[m.triangles[0].v[1]] == TexCoord{1, 0});
    CHECK(m.uvs[m.triangles[1].v[0]] == TexCoord{0.5f, 0.5f});
    CHECK(m.textures.size() == 1);
    for (const std::string& w : m.warnings) CHECK(w.find("`vt`") == std::string::npos);
  }
  SECTION("without: no uvs, the vertices of (v, vn, material), vt warned unused") {
    dir.write("m.mtl", "newmtl a\nKd 1 1 1\n");
    const Mesh m = load_obj(dir.file("t.obj"));
    CHECK(m.positions.size() == 4);
    CHECK(m.uvs.empty());
    CHECK(m.material_maps.empty());
    bool warned = false;
    for (const std::string& w : m.warnings) warned = warned || w.find("skipped 4 `vt`") != std::string::npos;
    CHECK(warned);
  }
  SECTION("a missing texture file is an error naming the MTL and line, or one warning") {
    dir.write("m.mtl", "newmtl a\nKd 1 1 1\n\nmap_Kd gone.png\n");
    CHECK_THROWS_WITH(load_obj(dir.file("t.obj")), Contains(dir.file("m.mtl") + ":4: `map_Kd`") && Contains("not found"));
    ObjOptions warn;
    warn.missing_textures = MissingTextures::warn;
    const Mesh m = load_obj(dir.file("t.obj"), warn);
    CHECK(m.maps_of(0) == nullptr);  // the constant alone
    size_t said = 0;
    for (const std::string& w : m.warnings) said += w.find("gone.png") != std::string::npos;
    CHECK(said == 1);
  }
}

TEST_CASE("the sampler's bilinear texel is the float64 reference (sRGB decode, periodic wrap, clamp)", "[textures]") {
  testing::TempDir dir;
  const Texture8 t = random_texture(5, 3, 7);
  OpenedTextures opened = opened_map(dir, t);
  const TextureSampler& sampler = *opened.sampler;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(-1.5, 2.5);
  for (int i = 0; i < 200; ++i) {
    const double s = coord(rng), tt = coord(rng);
    for (bool clamp : {false, true}) {
      const auto want = reference_texel(t, s, tt, clamp);
      const Rgb got = sampler.sample(0, float(s), float(tt), clamp, {}, TextureFilter::no_mip);
      INFO("s " << s << " t " << tt << " clamp " << clamp);
      CHECK(got.r == Approx(want[0]).margin(2e-6));
      CHECK(got.g == Approx(want[1]).margin(2e-6));
      CHECK(got.b == Approx(want[2]).margin(2e-6));
    }
  }
  // The base level OpenGL is given: the decoded texels, rows from the top.
  const LinearTexels base = sampler.base_level(0);
  REQUIRE(base.width == 5);
  CHECK(base.rgb[3 * (2 * 5 + 4) + 1] == Approx(decode(t.rgb[3 * (2 * 5 + 4) + 1])).margin(1e-7));
}

// The three filters on a map whose levels are known without the texture system: an 8 x 8
// float checker of single texels a and b. Any symmetric separable filter that halves it
// gives (a + b) / 2 in every texel (the a and b under each coarse texel pair off with
// equal weights), so every level from 1 on is the mean m. At the centre of an `a` texel,
// with a footprint w texels wide: the base level reads a; trilinear blends the two
// levels around the footprint, levels 0 and 1 by 2 (w / 2) - 1 for w in [1, 2]
// (OpenImageIO's rule, its derivatives the full pixel-to-pixel step), so 1.5 texels give
// (a + m) / 2; bilinear reads the coarser of the two alone, m.
TEST_CASE("trilinear blends two MIP levels, bilinear reads one, no_mip the base level", "[textures]") {
  testing::TempDir dir;
  const int side = 8;
  const float a = 0.2f, b = 0.8f, m = (a + b) / 2;
  std::vector<float> rgb(size_t(side * side * 3));
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      for (int c = 0; c < 3; ++c) rgb[size_t((y * side + x) * 3 + c)] = (x + y) % 2 == 0 ? a : b;
  const std::string path = dir.file("checker.exr");
  write_exr(path, side, side, rgb);
  // The core's pyramid (what renders) and OpenImageIO's TextureSystem (what it replaced).
  auto opener = GENERATE(&open_oiio_textures, &open_texture_system_textures);
  OpenedTextures opened = opener({{path, "m.mtl", 1, "map_Kd"}});
  REQUIRE(opened.failures.empty());
  const TextureSampler& sampler = *opened.sampler;
  const float s = 2.5f / side, t = 4.5f / side;  // texel (2, 4): an `a`
  auto at = [&](TextureFilter f, double texels) {
    const float d = float(texels / side);
    return sampler.sample(0, s, t, false, {d, 0, 0, d}, f).g;
  };
  struct Case {
    TextureFilter filter;
    double texels;
    float want;
  };
  for (const Case& c : {Case{TextureFilter::trilinear, 1.0, a}, Case{TextureFilter::trilinear, 1.5, (a + m) / 2},
                        Case{TextureFilter::trilinear, 3.0, m}, Case{TextureFilter::bilinear, 1.0, a},
                        Case{TextureFilter::bilinear, 1.5, m}, Case{TextureFilter::bilinear, 3.0, m},
                        Case{TextureFilter::no_mip, 1.5, a}, Case{TextureFilter::no_mip, 3.0, a}}) {
    INFO(to_string(c.filter) << " over " << c.texels << " texels");
    CHECK(at(c.filter, c.texels) == Approx(c.want).margin(1e-6));
  }
}

TEST_CASE("a textured quad's pixels are ka Ia + kd T N.L in every mode", "[textures]") {
  testing::TempDir dir;
  const Texture8 t = random_texture(4, 4, 11);
  write_png(dir.file("tex.png"), t);
  for (const std::string options : {"", "-s 2 2 -o 0.25 0", "-clamp on -s 1.5 1.5"}) {
    write_quad(dir, options);
    const Scene scene = prepare_scene(parse_scene(quad_scene, dir.file("s.json")));
    REQUIRE(scene.texture_sampler);
    const Accel accel(scene);
    const double scale = options.empty() ? 1 : options[1] == 's' ? 2 : 1.5, offset = options.empty() ? 0 : options[1] == 's' ? 0.25 : 0;
    const bool clamp = options.find("-clamp on") != std::string::npos;
    for (ShadingMode mode : {ShadingMode::none, ShadingMode::flat, ShadingMode::gouraud, ShadingMode::phong}) {
      RenderSettings rs = scene.settings;
      rs.shading = mode;
      rs.texture_filter = TextureFilter::no_mip;
      rs.aovs.uv = true;
      const Framebuffer fb = render(scene, accel, rs);
      size_t checked = 0;
      for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 24; ++x) {
          const auto [u, v] = quad_uv(x, y, 24, 60);
          if (u < 0.02 || u > 0.98 || v < 0.02 || v > 0.98) continue;  // near the outline
          const size_t i = fb.index(x, y);
          INFO(to_string(mode) << " " << options << " pixel " << x << " " << y);
          // Taken at the sample position in double: float rounding of the result only.
          CHECK(fb.uv[2 * i] == Approx(u).margin(2e-7));
          CHECK(fb.uv[2 * i + 1] == Approx(v).margin(2e-7));
          const auto texel = reference_texel(t, offset + scale * u, 1 - (scale * v), clamp);
          for (int c = 0; c < 3; ++c) {
            // none: kd T; lit: ka Ia + kd T max(N.L, 0) with N.L = 1.
            const double want = mode == ShadingMode::none ? 0.8 * texel[c] : 0.2 * 0.1 + 0.8 * texel[c];
            CHECK(fb.rgba[4 * i + c] == Approx(want).margin(2e-5));
          }
          ++checked;
        }
      CHECK(checked > 150);
    }
  }
}

TEST_CASE("render --texture-filter: one MIP level, two or the base level, said in the EXR", "[textures][cli]") {
  // A 16 x 16 checker of black and white texels (linear 0 and 1, mean 1/2) on the quad,
  // which spans about 13.9 of 24 pixels: 1.15 texels a pixel. Every MIP level from 1 on
  // is 1/2 everywhere (the checker test above), so `bilinear` (the coarser of levels 0
  // and 1) shows kd / 2 in every pixel; `trilinear` blends in some of level 0's checker,
  // `no_mip` all of it.
  testing::TempDir dir;
  Texture8 checker{16, 16, std::vector<unsigned char>(16 * 16 * 3)};
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      for (int c = 0; c < 3; ++c) checker.rgb[size_t((y * 16 + x) * 3 + c)] = (x + y) % 2 ? 255 : 0;
  write_png(dir.file("tex.png"), checker);
  write_quad(dir, "");
  const std::string scene = dir.write("s.json", quad_scene);
  auto spread = [&](const std::string& filter) {
    const std::string out = dir.file("f-" + filter + ".exr");
    const auto r = testing::run_shadecast(
        "render " + scene + " -o " + out + " --shading none --quiet" + (filter.empty() ? "" : " --texture-filter " + filter), dir);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    auto in = OIIO::ImageInput::open(out);
    REQUIRE(in);
    CHECK_THAT(in->spec().get_string_attribute("shadecast:settings"),
               Contains("texture_filter=" + (filter.empty() ? std::string("trilinear") : filter)));
    std::vector<float> px(24 * 24 * 4);
    REQUIRE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, px.data()));
    double lo = 1, hi = 0;
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 24; ++x) {
        const auto [u, v] = quad_uv(x, y, 24, 60);
        if (u < 0.05 || u > 0.95 || v < 0.05 || v > 0.95) continue;  // near the outline
        lo = std::min(lo, double(px[size_t(4 * (y * 24 + x))])), hi = std::max(hi, double(px[size_t(4 * (y * 24 + x))]));
      }
    return std::pair{lo, hi};
  };
  const auto one = spread("bilinear"), two = spread("trilinear"), base = spread("no_mip"), given = spread("");
  CHECK(one.first == Approx(0.4).margin(1e-6));  // kd T = 0.8 x 1/2
  CHECK(one.second == Approx(0.4).margin(1e-6));
  CHECK(two.second - two.first > 0.05);
  CHECK(base.second - base.first > two.second - two.first + 0.05);
  CHECK(given == two);  // trilinear is the default
  const auto bad = testing::run_shadecast("render " + scene + " -o " + dir.file("b.exr") + " --texture-filter mip", dir);
  CHECK(bad.exit_code == 1);
  CHECK_THAT(bad.output, Contains("--texture-filter: unknown filter \"mip\" (expected trilinear, bilinear or no_mip)"));
  CHECK_FALSE(std::filesystem::exists(dir.file("b.exr")));
}

TEST_CASE("a textured hit's (u, v) and footprint: the change of (u, v) one sample step right and down", "[textures]") {
  // The quad faces the camera at depth 3, so one pixel moves the ray's hit by
  // 3 (2 tan 30 deg / 24) in X (right) and in -Y (down), and u = (X + 1) / 2, v = (Y + 1) / 2.
  testing::TempDir dir;
  write_png(dir.file("tex.png"), random_texture(4, 4, 3));
  write_quad(dir, "");
  const Scene scene = prepare_scene(parse_scene(quad_scene, dir.file("s.json")));
  const Accel accel(scene);
  const Camera cam = Camera::from(scene.settings.camera, scene.origin);
  const double per_pixel = 3 * std::tan(3.14159265358979323846 / 6) / 24;
  for (const float spacing : {1.0f, 0.5f}) {  // supersample 1 and 2
    const SurfaceContext c{scene, cam, {true, PolygonMode::triangles}, false, accel.sphere_geometry(), 1, spacing};
    for (int y = 6; y < 18; y += 3)  // inside the quad: |X|, |Y| < 1
      for (int x = 6; x < 18; x += 3) {
        INFO("spacing " << spacing << " pixel " << x << " " << y);
        const Vec3 dir = cam.ray_direction(float(x), float(y), 0.5f, 0.5f);
        Hit h;
        accel.trace_packet(cam.eye, &dir, 1, &h);
        REQUIRE(h.geom == 0);
        TexturedHit tex;
        tex.sample_x = x + 0.5, tex.sample_y = y + 0.5;
        texture_coordinates(c, scene.meshes[0], h, dir, tex);
        const auto [u, v] = quad_uv(x, y, 24, 60);
        CHECK(tex.uv.u == Approx(u).margin(2e-7));
        CHECK(tex.uv.v == Approx(v).margin(2e-7));
        CHECK(tex.footprint.dsdx == Approx(spacing * per_pixel).epsilon(1e-5));
        CHECK(tex.footprint.dtdx == Approx(0).margin(1e-7));
        CHECK(tex.footprint.dsdy == Approx(0).margin(1e-7));
        CHECK(tex.footprint.dtdy == Approx(-spacing * per_pixel).epsilon(1e-5));
      }
  }
}

TEST_CASE("flat and Gouraud modulate the light's per-term sums per sample", "[textures]") {
  // A point light in front of the quad: D and S vary over it. Flat lights the polygon
  // once at its mean (0, 0, 0) with N = +Z: D = max(N.L, 0) I / (a0) and the specular
  // power there; each pixel is then ka T Ia + kd T D + ks S, T its own texel (here
  // map_Kd and map_Ks both), which a per-pixel texel and one polygon-wide D, S give.
  testing::TempDir dir;
  const Texture8 t = random_texture(4, 4, 5);
  write_png(dir.file("tex.png"), t);
  write_quad(dir, "", "Ks 0.5 0.5 0.5\nNs 8\nmap_Ks tex.png\n");
  std::string json = quad_scene;
  json.replace(json.find(R"({"type": "directional", "direction": [0, 0, -1], "color": [1, 1, 1]})"),
               std::string(R"({"type": "directional", "direction": [0, 0, -1], "color": [1, 1, 1]})").size(),
               R"({"type": "point", "position": [0.3, 0.2, 2], "color": [1, 1, 1]})");
  const Scene scene = prepare_scene(parse_scene(json, dir.file("s.json")));
  const Accel accel(scene);
  RenderSettings rs = scene.settings;
  rs.shading = ShadingMode::flat;
  rs.texture_filter = TextureFilter::no_mip;
  const Framebuffer fb = render(scene, accel, rs);
  // At the mean P = 0: L = (0.3, 0.2, 2) / |.|, V = (0, 0, 1), R = 2 (N.L) N - L.
  const double len = std::sqrt(0.09 + 0.04 + 4), nl = 2 / len;
  const double rz = 2 * nl - nl, rx = -0.3 / len, ry = -0.2 / len;
  (void)rx, (void)ry;
  const double spec = std::pow(rz, 8);  // V.R = R.z
  for (int y = 6; y < 18; y += 3)
    for (int x = 6; x < 18; x += 3) {
      const auto [u, v] = quad_uv(x, y, 24, 60);
      const auto texel = reference_texel(t, u, 1 - v);
      const size_t i = fb.index(x, y);
      for (int c = 0; c < 3; ++c) {
        const double want = 0.2 * 0.1 + 0.8 * texel[c] * nl + 0.5 * texel[c] * spec;
        CHECK(fb.rgba[4 * i + c] == Approx(want).margin(2e-5));
      }
    }
}

TEST_CASE("the command line: a textured render, a missing texture file, and --missing-textures warn", "[textures]") {
  testing::TempDir dir;
  write_png(dir.file("tex.png"), random_texture(4, 4, 2));
  write_quad(dir, "");
  dir.write("s.json", quad_scene);
  const auto ok = testing::run_shadecast(fmt::format("render {} -o {} --aov uv --quiet", dir.file("s.json"), dir.file("o.exr")), dir);
  CHECK(ok.exit_code == 0);
  dir.write("quad.mtl", "newmtl tex\nKd 0.8 0.8 0.8\nmap_Kd gone.png\n");
  const auto bad = testing::run_shadecast(fmt::format("render {} -o {}", dir.file("s.json"), dir.file("o2.exr")), dir);
  CHECK(bad.exit_code == 1);
  CHECK_THAT(bad.output, Contains("quad.mtl:3: `map_Kd`") && Contains("gone.png"));
  CHECK_FALSE(std::filesystem::exists(dir.file("o2.exr")));
  const auto warn = testing::run_shadecast(
      fmt::format("render {} -o {} --missing-textures warn", dir.file("s.json"), dir.file("o3.exr")), dir);
  CHECK(warn.exit_code == 0);
  CHECK_THAT(warn.output, Contains("gone.png") && Contains("constant"));
}

// The core's pyramid (src/textures/mipmap.h) replaced OpenImageIO's TextureSystem as the
// renderer's filter (issue 34 item 7). Stated tolerance: 2e-6 absolute (texels in
// [0, 1]) between the two, every filter, both wraps, footprints from a tenth of a texel
// to the whole map, even and odd sizes (OpenImageIO's automip: a level's texel is the
// bilinear value of the level above at its centre).
TEST_CASE("the core's MIP pyramid filters as OpenImageIO's TextureSystem, within 2e-6", "[textures]") {
  testing::TempDir dir;
  for (const auto& [w, h] : {std::pair{64, 64}, std::pair{37, 23}, std::pair{16, 5}}) {
    const std::string path = dir.file(fmt::format("tex-{}x{}.png", w, h));
    write_png(path, random_texture(w, h, unsigned(w * h)));
    OpenedTextures core = open_oiio_textures({{path, "m.mtl", 1, "map_Kd"}});
    OpenedTextures oiio = open_texture_system_textures({{path, "m.mtl", 1, "map_Kd"}});
    REQUIRE(core.failures.empty());
    REQUIRE(oiio.failures.empty());
    std::mt19937 rng(unsigned(w + h));
    std::uniform_real_distribution<float> coord(-1.5f, 2.5f), exponent(std::log(0.1f), std::log(float(w)));
    std::uniform_int_distribution<int> sign(0, 1);
    double worst = 0;
    for (int i = 0; i < 2000; ++i) {
      const float s = coord(rng), t = coord(rng);
      auto d = [&] { return (sign(rng) ? 1 : -1) * std::exp(exponent(rng)) / float(w); };
      const TextureFootprint f{d(), d() * 0.3f, d() * 0.3f, d()};
      for (TextureFilter filter : texture_filters)
        for (bool clamp : {false, true}) {
          const Rgb a = core.sampler->sample(0, s, t, clamp, f, filter), b = oiio.sampler->sample(0, s, t, clamp, f, filter);
          worst = std::max({worst, std::fabs(double(a.r) - b.r), std::fabs(double(a.g) - b.g), std::fabs(double(a.b) - b.b)});
        }
    }
    INFO(w << " x " << h);
    CHECK(worst <= 2e-6);
  }
}

// Against the float64 reference: level 1 of a power-of-two map is the 2 x 2 box mean of
// the decoded texels; a footprint of 2 base texels reads it alone (trilinear's blend is
// 2 (4 x 2/8) - 1 = 1, bilinear's level the coarser), one of 1.5 blends levels 0 and 1
// half and half.
TEST_CASE("the pyramid's levels and trilinear blend are the float64 reference's", "[textures]") {
  testing::TempDir dir;
  const Texture8 t = random_texture(8, 8, 17);
  OpenedTextures opened = opened_map(dir, t);
  const TexelsD level0 = decoded(t), level1 = halved(level0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coord(-1.0, 2.0);
  for (int i = 0; i < 200; ++i) {
    const double s = coord(rng), tt = coord(rng);
    const auto one = reference_bilinear(level1, s, tt), zero = reference_bilinear(level0, s, tt);
    const float two_texels = 2.0f / 8, one_and_half = 1.5f / 8;
    const Rgb tri = opened.sampler->sample(0, float(s), float(tt), false, {two_texels, 0, 0, two_texels}, TextureFilter::trilinear);
    const Rgb bil = opened.sampler->sample(0, float(s), float(tt), false, {two_texels, 0, 0, two_texels}, TextureFilter::bilinear);
    const Rgb half = opened.sampler->sample(0, float(s), float(tt), false, {one_and_half, 0, 0, one_and_half},
                                            TextureFilter::trilinear);
    INFO("s " << s << " t " << tt);
    CHECK(tri.g == Approx(one[1]).margin(2e-6));
    CHECK(bil.b == Approx(one[2]).margin(2e-6));
    CHECK(half.r == Approx((zero[0] + one[0]) / 2).margin(2e-6));
  }
}

TEST_CASE("a map's memory is its pyramid: every level's RGB floats, and no more", "[textures]") {
  testing::TempDir dir;
  write_png(dir.file("a.png"), random_texture(8, 8, 1));
  write_png(dir.file("b.png"), random_texture(37, 23, 2));
  OpenedTextures opened = open_oiio_textures({{dir.file("a.png"), "m.mtl", 1, "map_Kd"}, {dir.file("b.png"), "m.mtl", 2, "map_Ka"}});
  REQUIRE(opened.failures.empty());
  // 8 x 8, 4 x 4, 2 x 2, 1 x 1; 37 x 23, 18 x 11, 9 x 5, 4 x 2, 2 x 1, 1 x 1.
  const size_t a = (64 + 16 + 4 + 1) * 12, b = (37 * 23 + 18 * 11 + 9 * 5 + 4 * 2 + 2 * 1 + 1) * 12;
  CHECK(mipmap_bytes(8, 8) == a);
  CHECK(mipmap_bytes(37, 23) == b);
  CHECK(opened.sampler->memory_bytes() == a + b);
}

namespace {
// A 4 x 2 float map of 0.5 with texel (3, 1)'s G set to `value`, opened.
OpenedTextures map_with(const testing::TempDir& dir, float value) {
  std::vector<float> rgb(4 * 2 * 3, 0.5f);
  rgb[(1 * 4 + 3) * 3 + 1] = value;
  write_exr(dir.file("odd.exr"), 4, 2, rgb);
  return open_oiio_textures({{dir.file("odd.exr"), "m.mtl", 3, "map_Kd"}});
}
}  // namespace

TEST_CASE("a map's texels inside the proved range: non-finite and over 1e30 refused, negative clamped at 0",
          "[textures][errors]") {
  testing::TempDir dir;
  for (const auto& [value, says] : {std::pair{std::nanf(""), "texel (3, 1) G is nan: a map's texels must be finite"},
                                    std::pair{INFINITY, "texel (3, 1) G is inf"},
                                    std::pair{-INFINITY, "texel (3, 1) G is -inf"},
                                    std::pair{3e38f, "texel (3, 1) G is 3e+38, beyond the 1e+30"}}) {
    const OpenedTextures opened = map_with(dir, value);
    REQUIRE(opened.failures.size() == 1);
    CHECK_THAT(opened.failures[0], Contains("m.mtl:3: `map_Kd`: texture file \"" + dir.file("odd.exr") + "\"") && Contains(says));
  }
  // The largest float at most 1e30 is inside (float's 1e30f is 1.00000002e30, outside).
  const float largest_inside = std::nextafter(1e30f, 0.0f);
  const OpenedTextures largest = map_with(dir, largest_inside);
  CHECK(largest.failures.empty());
  CHECK(largest.sampler->max_texel(0) == largest_inside);
  CHECK_THAT(map_with(dir, 1e30f).failures.at(0), Contains("beyond the 1e+30"));
  const OpenedTextures negative = map_with(dir, -1.0f);
  CHECK(negative.failures.empty());
  REQUIRE(negative.warnings.size() == 1);
  CHECK_THAT(negative.warnings[0], Contains("m.mtl:3: `map_Kd`") && Contains("odd.exr") &&
                                       Contains("1 negative texel values (the first at texel (3, 1) G) clamped at 0"));
  const Rgb at = negative.sampler->sample(0, 3.5f / 4, 1.5f / 2, false, {}, TextureFilter::no_mip);
  CHECK(at.g == 0.0f);
  CHECK(at.r == 0.5f);
}

TEST_CASE("a map of -1 is 0: the layers still add up to RGB, and the map is named once", "[textures][layers]") {
  testing::TempDir dir;
  write_exr(dir.file("neg.exr"), 2, 2, std::vector<float>(12, -1.0f));
  write_quad(dir, "");
  dir.write("quad.mtl", "newmtl tex\nKa 0.2 0.2 0.2\nKd 0.8 0.8 0.8\nKs 0.5 0.5 0.5\nNs 4\nmap_Kd neg.exr\n");
  std::string json = quad_scene;
  json.replace(json.find(R"("direction": [0, 0, -1])"), std::string(R"("direction": [0, 0, -1])").size(),
               R"("direction": [0.2, 0.1, -1])");
  const Scene scene = prepare_scene(parse_scene(json, dir.file("s.json")));
  size_t named = 0;
  for (const Mesh& m : scene.meshes)
    for (const std::string& w : m.warnings) named += w.find("neg.exr") != std::string::npos && w.find("clamped at 0") != std::string::npos;
  CHECK(named == 1);
  const Accel accel(scene);
  for (ShadingMode mode : {ShadingMode::none, ShadingMode::flat, ShadingMode::gouraud, ShadingMode::phong}) {
    RenderSettings rs = scene.settings;
    rs.shading = mode;
    rs.aovs.ambient = rs.aovs.diffuse = rs.aovs.specular = true;
    const Framebuffer fb = render(scene, accel, rs);
    size_t covered = 0, bad = 0;
    for (size_t i = 0; i < fb.pixels(); ++i) {
      if (fb.rgba[4 * i + 3] != 1) continue;
      ++covered;
      const Rgb* l = &fb.layers[3 * i];
      const Rgb sum = l[0] + l[1] + l[2];
      bad += l[1].r != 0 || std::fabs(sum.r - fb.rgba[4 * i]) > 2e-6f || std::fabs(sum.g - fb.rgba[4 * i + 1]) > 2e-6f;
      if (mode != ShadingMode::none) bad += std::fabs(l[0].r - 0.02f) > 1e-6f;  // ka Ia = 0.2 x 0.1
    }
    INFO(to_string(mode));
    CHECK(covered > 100);
    CHECK(bad == 0);
  }
}

TEST_CASE("the range proof covers maps: a coefficient times its map's largest texel over 1e30 is refused",
          "[textures][errors]") {
  testing::TempDir dir;
  write_exr(dir.file("big.exr"), 2, 2, std::vector<float>(12, 1e29f));
  write_quad(dir, "");
  dir.write("quad.mtl", "newmtl tex\nKd 0.5 0.5 0.5\nmap_Kd big.exr\n");
  CHECK_NOTHROW(prepare_scene(parse_scene(quad_scene, dir.file("s.json"))));  // 0.5e29 I
  dir.write("quad.mtl", "newmtl tex\nKd 100 100 100\nmap_Kd big.exr\n");
  CHECK_THROWS_WITH(prepare_scene(parse_scene(quad_scene, dir.file("s.json"))),
                    Contains("1e+31") && Contains("their maps' texels too large"));
}

TEST_CASE("the command line refuses a map with a NaN texel, naming the map and the texel", "[textures][errors][cli]") {
  testing::TempDir dir;
  std::vector<float> rgb(12, 0.5f);
  rgb[4] = std::nanf("");  // texel (1, 0) G
  write_exr(dir.file("nan.exr"), 2, 2, rgb);
  write_quad(dir, "");
  dir.write("quad.mtl", "newmtl tex\nKd 0.8 0.8 0.8\nmap_Kd nan.exr\n");
  dir.write("s.json", quad_scene);
  const auto r = testing::run_shadecast(fmt::format("render {} -o {}", dir.file("s.json"), dir.file("o.exr")), dir);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("quad.mtl:3: `map_Kd`") && Contains("nan.exr") && Contains("texel (1, 0) G is nan"));
  CHECK_FALSE(std::filesystem::exists(dir.file("o.exr")));
}
