// SPDX-License-Identifier: Apache-2.0
// The strict OBJ / MTL reader (docs/obj.md): each malformed case refused with FILE:LINE,
// the well-formed variants read, the skipped statements warned about once per kind, and
// the Mesh the same bit for bit for any thread count and chunk size.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <tuple>
#include <vector>

#include <fmt/format.h>

#include "helpers.h"
#include "shadecast/base/error.h"
#include "base/memory_stats.h"
#include "scene/mesh_generator.h"
#include "scene/mesh_loader.h"
#include "scene/mtl_reader.h"

using namespace shadecast;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

std::string refusal(const std::string& obj, const std::string& mtl = "") {
  try {
    (void)parse_obj(obj, mtl, "t.obj");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(loaded)";
}

template <class T>
bool same_bytes(const T* a, const T* b, size_t n) {
  return n == 0 || std::memcmp(a, b, n * sizeof(T)) == 0;
}

// Every field the loader fills, compared bit for bit (floats by their bytes, so -0 and
// 0 differ).
void require_identical(const Mesh& a, const Mesh& b) {
  REQUIRE(a.positions.size() == b.positions.size());
  CHECK(same_bytes(a.positions.data(), b.positions.data(), a.positions.padded_size()));
  REQUIRE(a.normals.size() == b.normals.size());
  CHECK(same_bytes(a.normals.data(), b.normals.data(), a.normals.size()));
  CHECK(a.position_id == b.position_id);
  CHECK(a.position_count == b.position_count);
  CHECK(std::memcmp(&a.offset, &b.offset, sizeof a.offset) == 0);
  REQUIRE(a.triangles.size() == b.triangles.size());
  CHECK(same_bytes(a.triangles.data(), b.triangles.data(), a.triangles.size()));
  CHECK(a.material_ids == b.material_ids);
  REQUIRE(a.materials.size() == b.materials.size());
  CHECK(same_bytes(a.materials.data(), b.materials.data(), a.materials.size()));
  CHECK(a.warnings == b.warnings);
}

}  // namespace

TEST_CASE("malformed numbers are refused with file, line and column", "[obj_reader][errors]") {
  struct Case {
    const char* line;
    const char* says;
  };
  const Case cases[] = {
      {"v nan 0 0", "\"nan\" is not a finite number"},
      {"v inf 0 0", "\"inf\" is not a finite number"},
      {"v 0 -inf 0", "\"-inf\" is not a finite number"},
      {"v 1e999 0 0", "not a finite number"},
      {"v abc 0 0", "\"abc\" is not a number"},
      {"v 1,5 0 0", "decimal comma"},
      {"v 1 0", "`v` has 2 values"},
      {"v", "`v` has 0 values"},
      {"v 1 0 0x", "\"0x\" is not a number (characters after the number)"},
      {"v 1 0 0 1 2", "`v` has 5 values"},
      {"v 1 2 3 4 5 6 7", "more than 6 values"},
      {"v 1e38 0 0", "out of float's range"},
      {"v +-1 0 0", "\"+-1\" is not a number"},
      {"v 1e 0 0", "\"1e\" is not a number"},
      {"vn 0 0", "`vn` has 2 values"},
      {"vn 0 0 1 1", "more than 3 values"},
      {"vn 0 nan 1", "not a finite number"},
      {"vt", "`vt` has 0 values"},
      {"vt 0.5 abc", "\"abc\" is not a number"},
      {"vt 0 0 0 0", "more than 3 values"},
      // Issue 33: checked in float, as the lookup computes: finite in double, inf in float.
      {"vt 1e39 0", "`vt` value 1 (1e+39) is out of float's range"},
      {"vt 0 -1e20", "`vt` value 2 (-1e+20) is beyond the 1e+18 a texture coordinate may be"},
  };
  for (const Case& c : cases) {
    INFO(c.line);
    const std::string msg = refusal(tri + "# a comment\n" + c.line + "\nf 1 2 3\n");
    CHECK_THAT(msg, StartsWith("t.obj:5:") && Contains(c.says));
  }
  // The column points at the bad token.
  CHECK_THAT(refusal("v 1 2 abc\nf 1 1 1\n"), StartsWith("t.obj:1:7:"));
  CHECK_THAT(refusal("\tv  1   xyz 2\n"), StartsWith("t.obj:1:9:"));
}

TEST_CASE("malformed faces are refused with file and line", "[obj_reader][errors]") {
  struct Case {
    const char* line;
    const char* says;
  };
  const Case cases[] = {
      {"f 1 2 x", "vertex index \"x\" is not a number"},
      {"f 1 2/a 3", "texture coordinate index \"a\" is not a number"},
      {"f 1 2//b 3", "normal index \"b\" is not a number"},
      {"f 1 2 0", "vertex index 0"},
      {"f 1 2 3.5", "\"3.5\" is not a whole number"},
      {"f 1 2 3e0", "is not a whole number"},
      {"f 1 2 4294967296", "does not fit in 32 bits"},
      {"f 1 2 99999999999999999999999", "does not fit in 32 bits"},
      {"f 1 2", "at least 3 corners; this one has 2"},
      {"f", "at least 3 corners; this one has 0"},
      {"f 1 2 3 # fine", ""},
      {"f 1 2 3x", "unexpected \"x\""},
      {"f 1/1/1/1 2 3", "unexpected \"/\""},
      {"f 1/ 2/ 3/", "texture coordinate index (empty) is not a number"},
      {"f 1 2 9", "refers to vertex 9 but the file has 3"},
      {"f 1 2 4294967295", "refers to vertex 4294967295 but the file has 3"},
      {"f -1 -2 -4", "refers to vertex -4 (relative) but only 3 `v` lines precede it"},
      {"f 1//1 2//1 3//1", "refers to normal 1 but the file has 0"},
      {"f 1/2 2/1 3/1", "refers to texture coordinate 2 but the file has 1"},
      {"f 1/-2 2/1 3/1", "texture coordinate -2 (relative)"},
  };
  for (const Case& c : cases) {
    INFO(c.line);
    const std::string msg = refusal(tri + "vt 0 0\n" + c.line + "\n");
    if (*c.says == 0)
      CHECK(msg == "(loaded)");
    else
      CHECK_THAT(msg, StartsWith("t.obj:5:") && Contains(c.says));
  }
  // The first error in the file is the one reported, whatever the chunking.
  const std::string two = tri + "f 1 2 9\nf 1 2 x\n";  // range error first, syntax error second
  for (size_t chunk : {size_t(0), size_t(1), size_t(7)}) {
    ObjOptions o;
    o.chunk_bytes = chunk;
    CHECK_THROWS_WITH(parse_obj(two, "", "t.obj", o), StartsWith("t.obj:5:"));  // syntax errors come first
    CHECK_THROWS_WITH(parse_obj(tri + "f 1 2 9\nf 1 2 8\n", "", "t.obj", o), StartsWith("t.obj:4:"));
  }
}

TEST_CASE("well-formed variants are read", "[obj_reader]") {
  SECTION("exponents, signs, leading and trailing dots, w, tabs, CRLF") {
    const Mesh m = parse_obj("v 1e0 -2.5E-1 +.5\r\nv\t.25  +2.  1e+1 1.0\r\nv -0 0.0 3\r\nf\t1 2  3\r\n", "", "t.obj");
    REQUIRE(m.positions.size() == 3);
    // Positions relative to the bounding-box centre (x 0..1, y -0.25..2, z 0.5..10).
    const DVec3 c = m.offset;
    CHECK(c.x == 0.5);
    CHECK(c.y == 0.875);
    CHECK(c.z == 5.25);
    CHECK(m.positions[0] == Vec3{0.5f, -1.125f, -4.75f});
    CHECK(m.positions[1] == Vec3{-0.25f, 1.125f, 4.75f});
    CHECK(m.warnings.empty());
  }
  SECTION("a lone CR ends a line too") {
    const Mesh m = parse_obj("v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3\r", "", "t.obj");
    CHECK(m.triangles.size() == 1);
  }
  SECTION("a UTF-8 byte-order mark does not swallow the first line") {
    const Mesh m = parse_obj("\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "", "t.obj");
    CHECK(m.position_count == 3);
    CHECK(m.triangles.size() == 1);
    CHECK_THAT(refusal("\xEF\xBB\xBFv 0 0 x\n"), StartsWith("t.obj:1:7:"));
  }
  SECTION("v, v/vt, v//vn, v/vt/vn and negative indices") {
    const std::string obj =
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nvn 0 0 2\n"
        "f 1 2 3\nf 2/2 4/1 3/3\nf 1//1 2//2 3//1\nf -4/-3/-2 -3/-2/-1 -2/-1/-2\n";
    const Mesh m = parse_obj(obj, "", "t.obj");
    REQUIRE(m.triangles.size() == 4);
    // Corners: (1,-) (2,-) (3,-) | (2,-) (4,-) (3,-) | (1,1) (2,2) (3,1) | (1,1) (2,2) (3,1)
    CHECK(m.positions.size() == 7);
    const Triangle& t = m.triangles[3];
    CHECK(t.v[0] == m.triangles[2].v[0]);  // -4/-3/-2 is 1/1/1: the same vertex as 1//1
    CHECK(t.v[1] == m.triangles[2].v[1]);
    CHECK(t.v[2] == m.triangles[2].v[2]);
    CHECK(m.normals[t.v[1]] == Vec3{0, 0, 1});  // vn 0 0 2, normalised
    CHECK(m.normals[m.triangles[0].v[0]] == Vec3{0, 0, 0});  // none given
  }
  SECTION("relative indices count the lines before them, across chunks") {
    const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 5 5\nv 6 5 5\nv 5 6 5\nf -3 -2 -1\n";
    for (size_t chunk : {size_t(0), size_t(1), size_t(9)}) {
      ObjOptions o;
      o.chunk_bytes = chunk;
      const Mesh m = parse_obj(obj, "", "t.obj", o);
      REQUIRE(m.triangles.size() == 2);
      CHECK(m.position_id[m.triangles[0].v[0]] == 0);
      CHECK(m.position_id[m.triangles[1].v[0]] == 3);
      CHECK(m.position_id[m.triangles[1].v[2]] == 5);
    }
  }
  SECTION("o and g are ignored, comments anywhere") {
    const Mesh m = parse_obj("# head\no thing\ng a b\nv 0 0 0 # inline\nv 1 0 0\nv 0 1 0\n  # indented\nf 1 2 3\n", "",
                             "t.obj");
    CHECK(m.triangles.size() == 1);
    CHECK(m.warnings.empty());
  }
}

TEST_CASE("statements the renderer does not use are skipped with one warning per kind", "[obj_reader]") {
  const std::string obj = tri +
                          "vt 0 0\nvt 1 0\nvt 0 1\ns 1\ns off\nl 1 2\np 1\ncstype bspline\ncurv 0 1 1 2\n"
                          "parm u 0 1\nend\nfoo bar\nv 1 1 1 0.5 0.5 0.5\nf 1/1 2/2 3/3\ns 2\n";
  const Mesh m = parse_obj(obj, "", "t.obj");
  auto warning = [&](const std::string& kind) {
    size_t n = 0;
    std::string found;
    for (const std::string& w : m.warnings)
      if (w.find("`" + kind + "`") != std::string::npos && w.find("skipped") != std::string::npos) {
        ++n;
        found = w;
      }
    CHECK(n == 1);  // one per kind
    return found;
  };
  CHECK_THAT(warning("vt"), StartsWith("t.obj:") && Contains("skipped 3 `vt` statements"));
  // `s` is read (smoothing groups, test_smoothing.cpp): not skipped. The faces before
  // the first `s` line, and those after `s off`, are off.
  for (const std::string& w : m.warnings) CHECK(w.find("`s`") == std::string::npos);
  CHECK(m.face_groups == std::vector<uint32_t>(m.polygons.empty() ? m.triangles.size() : m.polygons.face_count(), 0));
  CHECK_THAT(warning("l"), Contains("skipped 1 `l` statement "));
  CHECK_THAT(warning("p"), Contains("skipped 1 `p` statement "));
  CHECK_THAT(warning("cstype"), Contains("free-form"));
  CHECK_THAT(warning("curv"), Contains("skipped 1"));
  CHECK_THAT(warning("parm"), Contains("skipped 1"));
  CHECK_THAT(warning("end"), Contains("skipped 1"));
  CHECK_THAT(warning("foo"), Contains("skipped 1"));
  bool colours = false;
  for (const std::string& w : m.warnings) colours = colours || w.find("vertex colours of 1 `v` line") != std::string::npos;
  CHECK(colours);
  CHECK(m.position_count == 4);
}

TEST_CASE("MTL files are read strictly", "[obj_reader][mtl]") {
  std::vector<std::string> warnings;
  SECTION("Kd with one value is grey; defaults are tinyobjloader's") {
    const auto m = parse_mtl("newmtl a\nKd 0.5\nnewmtl b\nKa 0.1 0.2 0.3\nmap_Kd tex.png\nnewmtl c\nmap_Kd t.png\nKd 1 0 0\n",
                             "m.mtl", warnings);
    REQUIRE(m.size() == 3);
    CHECK(m[0].material.kd == Rgb{0.5f, 0.5f, 0.5f});
    CHECK(m[0].material.ka == Rgb{0, 0, 0});
    CHECK(m[0].material.ks == Rgb{0, 0, 0});
    CHECK(m[0].material.ns == 1);
    CHECK(m[1].material.kd == Rgb{0.6f, 0.6f, 0.6f});  // a diffuse map without Kd
    CHECK(m[1].material.ka == Rgb{0.1f, 0.2f, 0.3f});
    CHECK(m[2].material.kd == Rgb{1, 0, 0});  // Kd after the map wins
    CHECK(m[1].maps.kd.present());  // the maps are read (test_textures.cpp)
    CHECK(warnings.empty());
  }
  SECTION("names keep their spaces; texture maps and the rest warned once per kind") {
    const auto m = parse_mtl("newmtl  my mat  \r\nNs 20\r\nd 0.5\r\nd 1\r\nillum 2\r\nTr 0\r\n", "m.mtl", warnings);
    REQUIRE(m.size() == 1);
    CHECK(m[0].name == "my mat");
    CHECK(m[0].material.ns == 20);
    CHECK(warnings.size() == 3);
  }
  struct Case {
    const char* text;
    const char* says;
  };
  const Case cases[] = {
      {"newmtl a\nKd 1 nan 0\n", "m.mtl:2:6: `Kd` value 2 \"nan\" is not a finite number"},
      {"newmtl a\nKd 0,5 0 0\n", "m.mtl:2:4: `Kd` value 1 \"0,5\" is not a number (a decimal comma"},
      {"newmtl a\nKs 1 1\n", "m.mtl:2:"},
      {"newmtl a\nKa 1 1 1 1\n", "m.mtl:2:"},
      {"newmtl a\nNs\n", "m.mtl:2:"},
      {"newmtl a\nNs 10 20\n", "m.mtl:2:"},
      {"newmtl a\nNs 1e50\n", "m.mtl:2:"},
      {"newmtl a\nKd 0.5 -0.1 0.5\n", "material \"a\": Kd must be finite and >= 0"},
      {"newmtl a\nNs -1\n", "material \"a\": Ns must be finite and >= 0"},
      {"Kd 1 1 1\n", "m.mtl:1:1: `Kd` before any `newmtl`"},
      {"newmtl a\nKd spectral file.rfl\n", "not supported"},
      {"newmtl a\nKd 1 1 1 x\n", "m.mtl:2:"},
  };
  for (const Case& c : cases) {
    INFO(c.text);
    CHECK_THROWS_WITH(parse_mtl(c.text, "m.mtl", warnings), Contains(c.says));
  }
}

TEST_CASE("a bad MTL is refused naming the OBJ line and the MTL file and line", "[obj_reader][mtl][errors]") {
  testing::TempDir dir;
  dir.write("m.mtl", "newmtl x\n\nKd 1 nan 0\n");
  const std::string p = dir.write("m.obj", "v 0 0 0\nmtllib m.mtl\nv 1 0 0\nv 0 1 0\nusemtl x\nf 1 2 3\n");
  CHECK_THROWS_WITH(load_obj(p), StartsWith(p + ":2:") && Contains(dir.file("m.mtl") + ":3:"));
}

TEST_CASE("materials resolve across mtllib files and chunks", "[obj_reader][mtl]") {
  testing::TempDir dir;
  dir.write("a.mtl", "newmtl red\nKd 1 0 0\n");
  dir.write("b b.mtl", "newmtl blue\nKd 0 0 1\nnewmtl red\nKd 0 1 0\n");  // the first `red` wins
  const std::string p = dir.write(
      "m.obj", "mtllib a.mtl b\\ b.mtl missing.mtl\n" + tri + "usemtl blue\nf 1 2 3\nusemtl red\nf 1 2 3\nusemtl nope\nf 1 2 3\nf 1 2 3\n");
  for (size_t chunk : {size_t(0), size_t(1)}) {
    ObjOptions o;
    o.chunk_bytes = chunk;
    const Mesh m = load_obj(p, o);
    REQUIRE(m.triangles.size() == 4);
    CHECK(m.materials[m.material_ids[0]].kd == Rgb{0, 0, 1});
    CHECK(m.materials[m.material_ids[1]].kd == Rgb{1, 0, 0});
    CHECK(m.materials[m.material_ids[2]].kd == Rgb{0.8f, 0.8f, 0.8f});  // OpenGL's default
    CHECK(m.material_ids[3] == m.material_ids[2]);
    CHECK(m.positions.size() == 9);  // three materials: three vertices per position
    REQUIRE(m.warnings.size() == 3);
    CHECK_THAT(m.warnings[0], Contains("missing.mtl") && Contains("not found"));
    CHECK_THAT(m.warnings[1], Contains("b b.mtl:3: material \"red\" is defined again (first at " + dir.file("a.mtl") + ":1)"));
    CHECK_THAT(m.warnings[2], StartsWith(p + ":9:") && Contains("\"nope\""));
  }
}

TEST_CASE("the Mesh is the same bit for bit for any thread count and chunk size", "[obj_reader]") {
  testing::TempDir dir;
  // A torus with normals, then extra faces with relative indices, n-gons, materials,
  // skipped statements and comments spread over the file.
  Mesh torus = make_torus(600, 1.0f, 0.3f);
  const std::string base = dir.file("torus.obj");
  write_obj(torus, base, true);
  std::ifstream in(base, std::ios::binary);
  std::string obj((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  obj = "mtllib m.mtl\r\nusemtl a\r\n" + obj;
  obj += "usemtl b\nv 3 0 0\nv 4 0 0\nv 4 1 0\nv 3.5 1.5 0\nv 3 1 -0\ns 1\nf -5 -4 -3 -2 -1\nvt 0 0\n";
  obj += "usemtl a\nf -5//-1 -4//-2 -3//-3\n# end\nusemtl c\nf 1 2 3\n";
  dir.write("m.mtl", "newmtl a\nKd 1 0 0\nnewmtl b\nKd 0 1 0\nNs 5\n");
  const std::string path = dir.write("all.obj", obj);
  ObjOptions one;
  one.threads = 1;
  one.chunk_bytes = size_t(1) << 30;
  const Mesh reference = load_obj(path, one);
  REQUIRE(reference.triangles.size() == torus.triangles.size() + 3 + 1 + 1);
  for (int threads : {1, 2, 4})
    for (size_t chunk : {size_t(0), size_t(1), size_t(13), size_t(4096)}) {
      INFO(threads << " threads, chunk " << chunk);
      ObjOptions o;
      o.threads = threads;
      o.chunk_bytes = chunk;
      require_identical(reference, load_obj(path, o));
      require_identical(reference, parse_obj(obj, "newmtl a\nKd 1 0 0\nnewmtl b\nKd 0 1 0\nNs 5\n", path, o));
    }
}

TEST_CASE("peak_resident_bytes reads VmHWM", "[obj_reader]") {
  const size_t before = peak_resident_bytes();
  CHECK(before > 1000000);  // a process with TBB and Catch2 is over 1 MB
  std::vector<char> big(64 << 20, 1);
  for (size_t i = 0; i < big.size(); i += 4096) big[i] = char(i);
  const size_t after = peak_resident_bytes();
  CHECK(after >= before);
  CHECK(after >= size_t(64) << 20);
  CHECK(big[4096] == char(4096));
}

TEST_CASE("skipped-statement warnings do not depend on the chunking (found by fuzzing)", "[obj_reader]") {
  // 40 kinds of unknown statement, some with keywords longer than the 24 bytes a kind is
  // named by, repeated in another order: the first 32 kinds are named, the rest lumped.
  std::string obj = tri + "f 1 2 3\n";
  for (int round = 0; round < 2; ++round)
    for (int k = 0; k < 40; ++k) {
      const int kind = round == 0 ? k : 39 - k;
      obj += fmt::format("kw{}{} 1 2\n", kind, kind % 3 == 0 ? "_and_a_very_long_keyword_tail" : "");
      if (kind % 7 == 0) obj += "f 1 2 3\n";
    }
  const Mesh whole = parse_obj(obj, "", "t.obj");
  REQUIRE(whole.warnings.size() == 33);
  CHECK_THAT(whole.warnings[0], Contains("skipped 2 `kw0_and_a_very_long_keyw` statements"));
  CHECK_THAT(whole.warnings[32], Contains("skipped 16 more statements of 8 other unknown kinds"));
  for (size_t chunk : {size_t(1), size_t(10), size_t(100)}) {
    ObjOptions o;
    o.chunk_bytes = chunk;
    o.threads = 2;
    CHECK(parse_obj(obj, "", "t.obj", o).warnings == whole.warnings);
  }
}

TEST_CASE("a big file (huge-page buffers) is the same bit for bit for any thread count and chunk size",
          "[obj_reader]") {
  // Over 8 MiB: the reader's arrays use 2 MiB pages and grow by mremap.
  testing::TempDir dir;
  const std::string path = dir.file("big.obj");
  write_obj(make_uv_sphere(110000, 2.0f), path, true);
  REQUIRE(std::filesystem::file_size(path) > (size_t(8) << 20));
  ObjOptions one;
  one.threads = 1;
  one.chunk_bytes = size_t(1) << 30;
  const Mesh reference = load_obj(path, one);
  CHECK(reference.triangles.size() >= 110000);
  for (int threads : {2, 3})
    for (size_t chunk : {size_t(0), size_t(65536), size_t(1) << 20}) {
      INFO(threads << " threads, chunk " << chunk);
      ObjOptions o;
      o.threads = threads;
      o.chunk_bytes = chunk;
      require_identical(reference, load_obj(path, o));
    }
}

// Issue 33: a map's -o and -s are bounded as `vt` is, so that o + s * u stays inside float
// (-s 1e38 with `vt` up to 10 made NaN pixels); refused with the MTL's file and line.
TEST_CASE("a map's -o and -s beyond the texture-coordinate bound are refused", "[obj_reader][errors]") {
  const std::string obj = "mtllib m.mtl\nusemtl a\n" + tri + "f 1 2 3\n";
  for (const char* option : {"-s 1e38 1e38", "-o 2e18 0", "-s 1 -1e19"}) {
    INFO(option);
    const std::string msg = refusal(obj, fmt::format("newmtl a\nKd 1 1 1\nmap_Kd {} tex.png\n", option));
    CHECK_THAT(msg, StartsWith("t.obj:1:") && Contains("m.mtl:3:") && Contains("values are limited to 1e+18"));
  }
  // At the bound itself both still load (the file is looked for only after the options).
  CHECK_THAT(refusal(obj, "newmtl a\nmap_Kd -s 1e18 1e18 -o -1e18 tex.png\n"), Contains("\"tex.png\" not found"));
}

// Issue 34: the corner dedup runs per range of positions in parallel; the vertex numbers
// must still be those of one pass in file order (first seen, first numbered), here
// computed by the test itself from the faces it wrote, over many chunks and ranges.
TEST_CASE("the parallel corner dedup numbers vertices in first-seen file order", "[obj_reader]") {
  const int positions = 60, normals = 3, faces = 400;
  std::string obj = "mtllib m.mtl\n";
  for (int i = 0; i < positions; ++i) obj += fmt::format("v {} {} {}\n", i % 7, i / 7, (i * 13) % 5);
  for (int i = 0; i < normals; ++i) obj += fmt::format("vn {} 1 0\n", i);
  std::map<std::tuple<int, int, int>, uint32_t> first_seen;
  std::vector<std::array<uint32_t, 3>> expected;
  std::vector<int> position_of;
  uint32_t seed = 12345;
  const auto next = [&seed](int n) { return int((seed = seed * 1103515245u + 12345u) >> 16) % n; };
  int material = 0;
  for (int f = 0; f < faces; ++f) {
    if (f % 37 == 0) obj += fmt::format("usemtl {}\n", "ab"[material = next(2)]);
    std::array<uint32_t, 3> tri{};
    obj += "f";
    for (int k = 0; k < 3; ++k) {
      const int v = next(positions), vn = next(normals + 1);  // vn == normals: none given
      obj += vn == normals ? fmt::format(" {}", v + 1) : fmt::format(" {}//{}", v + 1, vn + 1);
      const auto [it, fresh] = first_seen.try_emplace({v, vn, material}, uint32_t(first_seen.size()));
      if (fresh) position_of.push_back(v);
      tri[k] = it->second;
    }
    obj += "\n";
    expected.push_back(tri);
  }
  for (int threads : {1, 2, 4})
    for (size_t chunk : {size_t(0), size_t(64)}) {
      INFO(threads << " threads, chunk " << chunk);
      ObjOptions o;
      o.threads = threads;
      o.chunk_bytes = chunk;
      const Mesh m = parse_obj(obj, "newmtl a\nKd 1 0 0\nnewmtl b\nKd 0 1 0\n", "t.obj", o);
      REQUIRE(m.triangles.size() == expected.size());
      REQUIRE(m.positions.size() == first_seen.size());
      for (size_t t = 0; t < expected.size(); ++t)
        for (int k = 0; k < 3; ++k) REQUIRE(m.triangles[t].v[k] == expected[t][k]);
      for (size_t i = 0; i < position_of.size(); ++i) REQUIRE(m.position_id[i] == uint32_t(position_of[i]));
    }
}
