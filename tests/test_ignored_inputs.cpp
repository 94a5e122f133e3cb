// SPDX-License-Identifier: Apache-2.0
// What a scene ignores is said (issue 33, family 4): each case is a warning that names
// the file and the field, checked here against the inputs that trigger it and the
// inputs that must not.
#include <catch2/catch.hpp>

#include <filesystem>

#include "helpers.h"
#include "io/png_file.h"
#include "shadecast/base/error.h"
#include "scene/mesh_loader.h"
#include "scene/scene.h"
#include "scene/scene_loader.h"

using namespace shadecast;
using Catch::Matchers::Contains;

TEST_CASE("a scene material that drops an MTL's texture maps is warned about", "[ignored_inputs]") {
  SceneDesc d = load_scene(std::string(SHADECAST_SOURCE_DIR) + "/scenes/textured/spider.json");
  REQUIRE_FALSE(d.objects.empty());
  d.objects[0].material = Material{};
  const Scene dropped = prepare_scene(d);
  std::vector<std::string> all;
  for (const Mesh& m : dropped.meshes) all.insert(all.end(), m.warnings.begin(), m.warnings.end());
  bool said = false;
  for (const std::string& w : all)
    if (w.find("objects[0].material replaces the materials of") != std::string::npos) {
      CHECK_THAT(w, Contains("spider.json"));
      CHECK_THAT(w, Contains("texture map"));
      CHECK_THAT(w, Contains("leave `material` out to render them"));
      said = true;
    }
  CHECK(said);
  CHECK(dropped.textures.empty());  // and indeed no map is opened
  // A material over a mesh without maps drops nothing and says nothing.
  SceneDesc plain = load_scene(std::string(SHADECAST_SOURCE_DIR) + "/scenes/showcase.json");
  for (ObjectDesc& o : plain.objects) o.material = Material{};
  for (const Mesh& m : prepare_scene(plain).meshes)
    for (const std::string& w : m.warnings) CHECK(w.find("replaces the materials") == std::string::npos);
}

TEST_CASE("unused vt and a texture link loop are said as they are (issue 32 item 8, issue 33 family 10)", "[ignored_inputs]") {
  testing::TempDir dir;
  dir.write("t.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl a\nf 1/1 2/2 3/3\n");
  dir.write("m.mtl", "newmtl a\nKd 1 1 1\n");
  std::string said;
  for (const std::string& w : load_obj(dir.file("t.obj")).warnings)
    if (w.find("`vt`") != std::string::npos) said = w;
  CHECK_THAT(said, Contains("no material of this file has a texture map"));
  CHECK(said.find("does not texture") == std::string::npos);  // it does, where a map is given
  // A map that is a loop of symbolic links is a loop, not "not found".
  std::filesystem::create_symlink(dir.file("loop.png"), dir.file("loop.png"));
  dir.write("m.mtl", "newmtl a\nKd 1 1 1\nmap_Kd loop.png\n");
  CHECK_THROWS_WITH(load_obj(dir.file("t.obj")), Contains("texture file") && Contains("is a loop of symbolic links"));
}

namespace {

// The warnings of `mesh` that contain `what`.
std::vector<std::string> warnings_with(const Mesh& mesh, const std::string& what) {
  std::vector<std::string> out;
  for (const std::string& w : mesh.warnings)
    if (w.find(what) != std::string::npos) out.push_back(w);
  return out;
}

const char* quads_obj =
    "mtllib m.mtl\n"            // 1
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"  // 2-5
    "vt 0 0\nvt 1 0\nvt 1 1\n"  // 6-8
    "usemtl plain\n"            // 9
    "f 1 2 3\n"                 // 10: no vt, no map: nothing to say
    "usemtl mapped\n"           // 11
    "f 1/1 2/2 3/3\n"           // 12: every corner has one
    "# a comment\n"             // 13
    "f 1 3 4\n"                 // 14: the first face without
    "f 1/1 2/2 3\n";            // 15: one corner without

}  // namespace

TEST_CASE("faces without vt under a mapped material are said once, naming the first face's line", "[ignored_inputs]") {
  testing::TempDir dir;
  write_png(dir.file("t.png"), PreviewImage{2, 2, std::vector<uint8_t>(12, 200)});
  dir.write("m.mtl", "newmtl plain\nKd 1 1 1\nnewmtl mapped\nKd 1 1 1\nmap_Kd t.png\n");
  dir.write("q.obj", quads_obj);
  // The same line whatever the parse's chunks (one chunk, or a chunk every few lines).
  for (const size_t chunk : {size_t(0), size_t(24)}) {
    INFO("chunk bytes " << chunk);
    ObjOptions options;
    options.chunk_bytes = chunk;
    const std::vector<std::string> said = warnings_with(load_obj(dir.file("q.obj"), options), "`vt`");
    REQUIRE(said.size() == 1);
    CHECK_THAT(said[0], Contains(dir.file("q.obj") + ":14: a face of material \"mapped\", which has a texture map, "
                                                     "gives no `vt` for its corners (2 such faces in all)"));
    CHECK_THAT(said[0], Contains("(0, 0)"));
  }
  // Every face of the mapped material with its `vt`: nothing said.
  dir.write("q.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nusemtl plain\nf 1 2 3\n"
                     "usemtl mapped\nf 1/1 2/2 3/3\n");
  CHECK(warnings_with(load_obj(dir.file("q.obj")), "gives no `vt`").empty());
  // A file with no `vt` at all under a mapped material: every face, said once.
  dir.write("q.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nusemtl mapped\nf 1 2 3\nf 3 2 1\n");
  const std::vector<std::string> none = warnings_with(load_obj(dir.file("q.obj")), "gives no `vt`");
  REQUIRE(none.size() == 1);
  CHECK_THAT(none[0], Contains("q.obj:6:") && Contains("(2 such faces in all)"));
}

TEST_CASE("a map statement given twice in one material: the last is used, and said once", "[ignored_inputs]") {
  testing::TempDir dir;
  write_png(dir.file("first.png"), PreviewImage{2, 2, std::vector<uint8_t>(12, 200)});
  write_png(dir.file("last.png"), PreviewImage{2, 2, std::vector<uint8_t>(12, 100)});
  dir.write("t.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl a\nf 1/1 2/2 3/3\n");
  dir.write("m.mtl", "newmtl a\nKd 1 1 1\nmap_Kd first.png\nmap_Kd last.png\nnewmtl b\nmap_Ka first.png\n"
                     "map_Ka last.png\n");
  const Mesh mesh = load_obj(dir.file("t.obj"));
  const std::vector<std::string> said = warnings_with(mesh, "again");
  REQUIRE(said.size() == 1);
  CHECK(said[0] == dir.file("m.mtl") + ":4: material \"a\" gives `map_Kd` again (first at line 3); the last one is "
                                       "used (2 such repeated map statements in all)");
  REQUIRE(mesh.textures.size() == 1);
  CHECK(mesh.textures[0].path == dir.file("last.png"));
  // One statement of each map: nothing said.
  dir.write("m.mtl", "newmtl a\nKd 1 1 1\nmap_Kd first.png\nmap_Ka last.png\n");
  CHECK(warnings_with(load_obj(dir.file("t.obj")), "again").empty());
}

TEST_CASE("a material defined in two MTL files: the first is used, and said once", "[ignored_inputs]") {
  testing::TempDir dir;
  dir.write("t.obj", "mtllib m.mtl n.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
  dir.write("m.mtl", "newmtl a\nKd 0.25 0.25 0.25\nnewmtl b\nKd 1 1 1\n");
  dir.write("n.mtl", "# again\nnewmtl a\nKd 0.5 0.5 0.5\nnewmtl b\nKd 0 0 0\nnewmtl c\n");
  const Mesh mesh = load_obj(dir.file("t.obj"));
  const std::vector<std::string> said = warnings_with(mesh, "defined again");
  REQUIRE(said.size() == 1);
  CHECK(said[0] == dir.file("n.mtl") + ":2: material \"a\" is defined again (first at " + dir.file("m.mtl") +
                       ":1); the first definition is used (2 such materials in all)");
  CHECK(mesh.materials[mesh.material_ids[0]].kd.r == 0.25f);  // m.mtl's
  // Defined twice in one file: said by the MTL reader, as before, and not again here.
  dir.write("t.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
  dir.write("m.mtl", "newmtl a\nKd 0.25 0.25 0.25\nnewmtl a\nKd 1 1 1\n");
  const std::vector<std::string> once = warnings_with(load_obj(dir.file("t.obj")), "defined again");
  REQUIRE(once.size() == 1);
  CHECK_THAT(once[0], Contains("m.mtl:3: material \"a\" is defined again; the first definition"));
}

TEST_CASE("a token quoted from a file escapes every byte that is not printable ASCII", "[ignored_inputs]") {
  testing::TempDir dir;
  // A binary file's bytes (>= 0x80, as in a UTF-8 C1 control or a stray Latin-1 byte) and
  // control bytes, in a warning (an undefined material) and in an error (a number).
  dir.write("t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl x\xc2\x9b\xff\x01y\nf 1 2 3\n");
  const std::vector<std::string> said = warnings_with(load_obj(dir.file("t.obj")), "not defined");
  REQUIRE(said.size() == 1);
  CHECK_THAT(said[0], Contains("\"x\\xc2\\x9b\\xff\\x01y\""));
  dir.write("t.obj", "v 0 0 0\nv 1 \xe2\x80\xae" "0 0\n");
  try {
    load_obj(dir.file("t.obj"));
    FAIL("no error");
  } catch (const InputError& e) {
    const std::string m = e.what();
    CHECK_THAT(m, Contains("\\xe2\\x80\\xae"));
    for (const char c : m) CHECK(static_cast<unsigned char>(c) < 0x80);
  }
  for (const char c : said[0]) CHECK(static_cast<unsigned char>(c) < 0x80);
}
