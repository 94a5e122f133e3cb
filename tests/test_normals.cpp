// Face normals and the lecture's averaged vertex normals.
#include <catch2/catch.hpp>

#include "scene/mesh_loader.h"
#include "scene/normals.h"

using namespace shadecast;

TEST_CASE("face normal follows the counter-clockwise winding", "[normals]") {
  CHECK(face_normal({0, 0, 0}, {2, 0, 0}, {0, 3, 0}) == Vec3{0, 0, 1});
  CHECK(face_normal({0, 0, 0}, {0, 3, 0}, {2, 0, 0}) == Vec3{0, 0, -1});
  CHECK(face_normal({0, 0, 0}, {1, 1, 1}, {2, 2, 2}) == Vec3{0, 0, 0});  // zero area
}

TEST_CASE("averaged vertex normal at a cube corner is (1,1,1)/sqrt(3)", "[normals]") {
  // The +X, +Y and +Z faces of a cube meet at its corner (1, 1, 1), one triangle
  // each: N_v = (1, 1, 1) / sqrt(3).
  const std::string obj =
      "v 1 1 1\nv 1 0 1\nv 1 1 0\nv 0 1 1\nv 0 1 0\nv 0 0 1\n"
      "f 1 2 3\n"   // +X face
      "f 1 3 5\n"   // +Y face
      "f 1 6 2\n";  // +Z face
  Mesh m = parse_obj(obj, "", "cube-corner.obj");
  prepare_mesh(m);
  const float r = float(1 / std::sqrt(3.0));
  const Vec3 n = m.normals[0];
  CHECK(n.x == Approx(r));
  CHECK(n.y == Approx(r));
  CHECK(n.z == Approx(r));
}

TEST_CASE("averaged normals weight each face once, whatever its area", "[normals]") {
  // Two triangles at vertex 1: a large one facing +Z and a small one facing -X.
  const std::string obj = "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 -0.1\nv 0 0.1 0\nf 1 2 3\nf 1 5 4\n";
  Mesh m = parse_obj(obj, "", "t.obj");
  prepare_mesh(m);
  CHECK(m.face_normals[1] == Vec3{-1, 0, 0});
  const float r = float(1 / std::sqrt(2.0));
  CHECK(m.normals[0].x == Approx(-r));
  CHECK(m.normals[0].z == Approx(r));
}

TEST_CASE("cancelling faces: the vertex takes its first face's normal", "[normals]") {
  // Two triangles on the same plane with opposite windings share vertices 1 and 2.
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 1 4 2\n";
  Mesh m = parse_obj(obj, "", "c.obj");
  prepare_mesh(m);
  CHECK(m.face_normals[0] == Vec3{0, 0, 1});
  CHECK(m.face_normals[1] == Vec3{0, 0, -1});
  CHECK(m.normals[0] == Vec3{0, 0, 1});  // sum is zero: first face
  CHECK(m.normals[2] == Vec3{0, 0, 1});  // only in face 0
}

TEST_CASE("given vn are kept and normalised; zero vn are averaged", "[normals]") {
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 5\nvn 0 0 0\nvn 3 4 0\n"
      "f 1//1 2//2 3//3\n";
  Mesh m = parse_obj(obj, "", "n.obj");
  prepare_mesh(m);
  CHECK(m.normals[0] == Vec3{0, 0, 1});
  CHECK(m.normals[1] == Vec3{0, 0, 1});  // zero vn: the face's averaged normal
  CHECK(m.normals[2].x == Approx(0.6));
  CHECK(m.normals[2].y == Approx(0.8));
}
