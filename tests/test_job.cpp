// SPDX-License-Identifier: Apache-2.0
// The render job (src/job/): what it plans, lists and estimates, each checked against
// values worked out here by hand or made by another path (a real frame's image).
#include <catch2/catch.hpp>

#include <filesystem>

#include <fmt/format.h>

#include "helpers.h"
#include "base/content_hash.h"
#include "io/provenance.h"
#include "scene/normals_rule.h"
#include "io/png_file.h"
#include "io/frame_image.h"
#include "job/frame_memory.h"
#include "job/job_inputs.h"
#include "job/render_job.h"
#include "options/render_options.h"
#include "scene/scene_loader.h"
#include "shade/features.h"
#include "trace/render.h"
#include "shadecast/base/error.h"

using namespace shadecast;
using Catch::Matchers::Contains;

namespace {

const char* scene_text = R"({
  "camera": {"position": [0, 0, 4], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 20, "height": 10},
  "objects": [{"mesh": "quad.obj"}],
  "lights": [{"type": "point", "name": "key", "position": [2, 2, 4], "color": [1, 1, 1]},
             {"type": "directional", "name": "fill", "direction": [0, 0, -1], "color": [0.2, 0.2, 0.2]}]
})";
const char* quad_obj = "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nusemtl red\nf 1 2 3 4\n";
const char* quad_mtl = "newmtl red\nKd 0.8 0.1 0.1\n";
// Three cameras along x: frame f looks from (f, 0, 4).
std::string cams_text() {
  std::string text = "[";
  for (int f = 0; f < 3; ++f)
    text += fmt::format(R"({}{{"position": [{}, 0, 4], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, )"
                        R"("width": 16, "height": 12}})", f ? ", " : "", f);
  return text + "]";
}

std::string write_scene(const testing::TempDir& dir) {
  dir.write("quad.obj", quad_obj);
  dir.write("quad.mtl", quad_mtl);
  return dir.write("s.json", scene_text);
}

}  // namespace

TEST_CASE("frame_channels are the channels of the image a rendered frame becomes", "[job]") {
  testing::TempDir dir;
  const Scene scene = prepare_scene(load_scene(write_scene(dir)));
  const Accel accel(scene);
  for (const char* list : {"", "z", "n,id", "terms", "lights", "z,n,p,id,face,uv,terms,lights", "diffuse,lights"}) {
    INFO(list);
    RenderSettings s = scene.settings;
    s.aovs = parse_aov_option(list);
    const Image image = frame_image(render(scene, accel, s));
    CHECK(frame_channels(s.aovs, scene.light_names()) == image.channels);
  }
}

TEST_CASE("the frame memory estimate: framebuffer and image, plus the 8-bit preview", "[job]") {
  RenderSettings s;
  s.camera.width = 40;
  s.camera.height = 30;
  s.crop = Crop{0, 5, 10, 25};  // 10 x 20 pixels
  s.aovs.z = s.aovs.n = true;   // RGBA 16 + Z 4 + N 12 = 32 bytes a pixel
  CHECK(frame_memory_bytes(s, 2, false) == 2 * 200 * 32);
  CHECK(frame_memory_bytes(s, 2, true) == 2 * 200 * 32 + 200 * 3);
  s.aovs.lights = true;  // two lights: two RGB layers, 24 bytes more a pixel
  CHECK(frame_memory_bytes(s, 2, false) == 2 * 200 * (32 + 24));
  s.camera.width = s.camera.height = 1 << 20;
  s.crop.reset();
  try {
    check_frame_memory(s, 2, false, "here");
    FAIL("a 2^40-pixel frame was accepted");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Contains("here: a 1048576 x 1048576 frame needs about"));
    CHECK(std::string(e.what()).find("texture maps") == std::string::npos);
  }
  try {  // the maps' resident bytes are said beside the frame's need
    check_frame_memory(s, 2, false, "here", size_t(3) << 29);
    FAIL("a 2^40-pixel frame was accepted");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Contains("GiB beside the 1.50 GiB its texture maps hold, more than"));
  }
}

TEST_CASE("needs(): what a frame's settings read of the scene", "[job]") {
  RenderSettings s;
  for (const ShadingMode m : {ShadingMode::none, ShadingMode::flat, ShadingMode::gouraud, ShadingMode::phong}) {
    s.shading = m;
    s.aovs = {};
    const bool interpolated = m == ShadingMode::gouraud || m == ShadingMode::phong;
    CHECK((needs(s).vertex_normals == VertexNormals::always) == interpolated);
    CHECK(needs(s).hit_point == interpolated);
    s.aovs.z = true;
    CHECK(needs(s).hit_point);
    s.aovs = {};
    s.aovs.p = true;
    CHECK(needs(s).hit_point);
    s.aovs = {};
    s.aovs.n = s.aovs.id = true;  // read from the face and the choice alone
    CHECK(needs(s).hit_point == interpolated);
  }
}

TEST_CASE("a render job plans its frames, prepares what they need and lists its inputs", "[job]") {
  testing::TempDir dir;
  RenderRequest r;
  r.scene = write_scene(dir);
  r.cameras = dir.write("cams.json", cams_text());
  r.frames = FrameSpan{0, 2, 2};
  r.tile = {1, 3};
  r.output = dir.file("out/f_###.exr");
  r.preview = dir.file("out/p_#.png");
  r.overrides.shading = ShadingMode::flat;
  const RenderJob job = load_render_job(r);
  REQUIRE(job.frames.size() == 2);
  CHECK(job.frames[0].output == dir.file("out/f_000.exr"));
  CHECK(job.frames[1].output == dir.file("out/f_002.exr"));
  CHECK(job.frames[1].preview == dir.file("out/p_2.png"));
  CHECK(job.frames[1].settings.camera.position.x == 2);
  CHECK(job.frames[1].settings.shading == ShadingMode::flat);
  // Band 1 of 3 of 12 rows: rows 4 to 8 (tile_of: [12 i / n, 12 (i + 1) / n)).
  REQUIRE(job.frames[0].settings.crop);
  CHECK(job.frames[0].settings.crop->y0 == 4);
  CHECK(job.frames[0].settings.crop->y1 == 8);
  CHECK(job.sequence);
  for (const Mesh& m : job.scene.meshes) CHECK(m.normals.empty());  // flat reads none
  const std::vector<std::string> in = scene_inputs(job.scene, {r.cameras});
  CHECK(in == std::vector<std::string>{r.scene, dir.file("quad.obj"), dir.file("quad.mtl"), r.cameras});
  // Every frame's output is checked against every input, once the meshes are known.
  RenderRequest onto_mtl = r;
  onto_mtl.frames.reset();
  onto_mtl.output = dir.file("quad.mtl");
  onto_mtl.cameras.clear();
  CHECK_THROWS_WITH(load_render_job(onto_mtl), Contains("is the input file"));
  RenderRequest past = r;
  past.frames = FrameSpan{0, 3, 1};
  CHECK_THROWS_WITH(load_render_job(past), Contains("--frames 0:3: " + r.cameras + " holds 3 cameras (frames 0 to 2)"));
}

TEST_CASE("a texture map is an input: no output lands on it, by name or through a link", "[job]") {
  testing::TempDir dir;
  write_png(dir.file("tex.png"), PreviewImage{2, 2, std::vector<uint8_t>(12, 200)});
  std::filesystem::create_hard_link(dir.file("tex.png"), dir.file("hard.png"));
  std::filesystem::create_symlink(dir.file("tex.png"), dir.file("soft.png"));
  dir.write("quad.obj", "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                        "usemtl red\nf 1/1 2/2 3/3 4/4\n");
  dir.write("quad.mtl", "newmtl red\nKd 1 1 1\nmap_Kd tex.png\n");
  RenderRequest r;
  r.scene = dir.write("s.json", scene_text);
  const RenderJob job = load_render_job([&] {
    RenderRequest fine = r;
    fine.output = dir.file("x.exr");
    return fine;
  }());
  CHECK(scene_inputs(job.scene).back() == dir.file("tex.png"));
  for (const char* name : {"tex.png", "hard.png", "soft.png"}) {
    INFO(name);
    for (const bool preview : {false, true}) {
      RenderRequest onto = r;
      onto.output = dir.file(preview ? "x.exr" : name);
      if (preview) onto.preview = dir.file(name);
      CHECK_THROWS_WITH(load_render_job(onto), Contains("is the input file " + dir.file("tex.png")));
    }
  }
  CHECK(std::filesystem::file_size(dir.file("tex.png")) > 0);
}

TEST_CASE("every render setting, the scene's preparation and each map's content change the provenance", "[job]") {
  // Each setting of RenderSettings that can change a pixel, changed one at a time (crop is
  // recorded as the tile, threads changes no bit).
  using Change = void (*)(RenderSettings&);
  const std::pair<const char*, Change> changes[] = {
      {"camera.position", [](RenderSettings& s) { s.camera.position.x += 0.25f; }},
      {"camera.look_at", [](RenderSettings& s) { s.camera.look_at.y += 0.25f; }},
      {"camera.up", [](RenderSettings& s) { s.camera.up = {1, 1, 0}; }},
      {"camera.fov_y", [](RenderSettings& s) { s.camera.fov_y += 1; }},
      {"camera.width", [](RenderSettings& s) { s.camera.width += 1; }},
      {"camera.height", [](RenderSettings& s) { s.camera.height += 1; }},
      {"shading", [](RenderSettings& s) { s.shading = ShadingMode::flat; }},
      {"specular_model", [](RenderSettings& s) { s.specular_model = SpecularModel::blinn; }},
      {"interpolation", [](RenderSettings& s) { s.interpolation = Interpolation::screen; }},
      {"polygons", [](RenderSettings& s) { s.polygons = PolygonMode::triangles; }},
      {"flat_point", [](RenderSettings& s) { s.flat_point = FlatPoint::first_vertex; }},
      {"texture_filter", [](RenderSettings& s) { s.texture_filter = TextureFilter::bilinear; }},
      {"two_sided", [](RenderSettings& s) { s.two_sided = false; }},
      {"supersample", [](RenderSettings& s) { s.supersample = 3; }},
      {"aovs", [](RenderSettings& s) { s.aovs.face = true; }},
      {"kernel", [](RenderSettings& s) { s.kernel = KernelRequest::generic; }},
      {"sample_offset_x", [](RenderSettings& s) { s.sample_offset_x = 0.125f; }},
      {"sample_offset_y", [](RenderSettings& s) { s.sample_offset_y = 0.125f; }},
  };
  const RenderSettings base;
  for (const auto& [name, change] : changes) {
    INFO(name);
    RenderSettings s = base;
    change(s);
    CHECK(settings_text(s) != settings_text(base));
  }
  RenderSettings threads = base;
  threads.threads = 3;
  CHECK(settings_text(threads) == settings_text(base));

  // The preparation and the maps, through the job.
  testing::TempDir dir;
  write_png(dir.file("tex.png"), PreviewImage{2, 2, std::vector<uint8_t>(12, 200)});
  dir.write("quad.obj", "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                        "usemtl red\nf 1/1 2/2 3/3 4/4\n");
  dir.write("quad.mtl", "newmtl red\nKd 1 1 1\nmap_Kd tex.png\n");
  RenderRequest r;
  r.scene = dir.write("s.json", scene_text);
  r.output = dir.file("x.exr");
  const auto settings_of = [&](const RenderRequest& q) {
    const RenderJob job = load_render_job(q);
    const ImageMetadata m = job.provenance(job.frames[0], false);
    const std::string* maps = find_attribute(m, "shadecast:maps_sha256");
    return std::make_pair(*find_attribute(m, "shadecast:settings"), maps ? *maps : "(none)");
  };
  const auto [settings, maps] = settings_of(r);
  CHECK_THAT(settings, Contains(" normals=obj missing_textures=error"));
  for (const char* rule : {"all", "faces", "30", "30.5"}) {
    RenderRequest q = r;
    q.normals = parse_normals_rule(rule);
    CHECK_THAT(settings_of(q).first, Contains(std::string(" normals=") + rule + " "));
  }
  RenderRequest warn = r;
  warn.missing_textures = MissingTextures::warn;
  CHECK_THAT(settings_of(warn).first, Contains("missing_textures=warn"));
  CHECK(maps == sha256_of_file(dir.file("tex.png")));
  write_png(dir.file("tex.png"), PreviewImage{2, 2, std::vector<uint8_t>(12, 100)});  // another map
  CHECK(settings_of(r).second != maps);
  std::filesystem::remove(dir.file("tex.png"));  // not found, under warn: no map, none recorded
  CHECK(settings_of(warn).second == "(none)");
}

TEST_CASE("each option of the render options table changes the provenance, but --threads", "[job]") {
  // Driven by the table (options/render_options.h), so that a new option is checked as it
  // is added: each value its --help offers (each name, each AOV, the two least integers of
  // its range) is tried alone; one must change the recorded provenance of the job.
  testing::TempDir dir;
  RenderRequest r;
  r.scene = write_scene(dir);
  r.output = dir.file("x.exr");
  const auto provenance_of = [](const RenderRequest& q) {
    const RenderJob job = load_render_job(q);
    return job.provenance(job.frames[0], false);
  };
  const ImageMetadata base = provenance_of(r);
  const auto values_of = [](const RenderOption& o) {
    std::vector<std::string> values;
    const std::string& form = o.value_form;
    if (form.find('|') != std::string::npos) {
      for (size_t b = 0; b <= form.size();) {
        const size_t e = std::min(form.find('|', b), form.size());
        values.push_back(form.substr(b, e - b));
        b = e + 1;
      }
    } else if (form.starts_with("INT in [")) {
      const int lo = std::stoi(form.substr(8));
      values = {std::to_string(lo), std::to_string(lo + 1), std::to_string(lo + 2)};
    } else if (form == "LIST") {
      for (const AovInfo& i : aov_table) values.push_back(i.name);
    }
    return values;
  };
  size_t checked = 0;
  for (const RenderOption& o : render_options()) {
    INFO("--" << o.name << " " << o.value_form);
    const std::vector<std::string> values = values_of(o);
    REQUIRE_FALSE(values.empty());  // a value form this test does not know: teach it
    std::vector<std::string> changed;
    for (const std::string& v : values) {
      RenderRequest q = r;
      set_render_option(q.overrides, o.name, v);
      if (!provenance_difference(base, provenance_of(q)).empty()) changed.push_back(v);
    }
    if (std::string(o.name) == "threads") CHECK(changed.empty());  // no bit depends on it
    else CHECK_FALSE(changed.empty());
    ++checked;
  }
  CHECK(checked == render_options().size());
}
