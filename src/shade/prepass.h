// The per-frame pre-pass, what a rasterizer's vertex stage does: flat shading's one
// intensity per triangle and Gouraud shading's intensity per vertex, each computed once
// per frame in parallel before any pixel, so that per pixel flat is a lookup and
// Gouraud an interpolation of three colours (cheaper than Phong, as the lecture says).
// Items are lit 16 at a time through point_lighting.h, so the generic and the
// specialised kernels share this one pass.
#pragma once

#include <vector>

#include "scene/scene.h"
#include "shade/point_lighting.h"

namespace shadecast {

// Each item (face, vertex or material) holds `stride` values: its colour, then its
// layers (layers.h). Item i's colour is at [i * stride].
struct MeshPrepass {
  size_t stride = 1;
  // flat: per triangle, lit at its centroid (or first vertex) with its face normal on
  // the side the eye sees (the two-sided rule); a triangle of a lecture polygon holds
  // its polygon's value, lit once at the polygon's mean (or first corner) with its
  // Newell normal.
  std::vector<Rgb> face;
  // gouraud: per vertex, lit with the vertex normal N on the front and with -N on the
  // back. The two-sided rule decides per triangle which side the eye sees, so a vertex
  // is lit on each side that some triangle using it shows (a closed mesh seen from
  // outside: about one side per vertex); the values of a side no triangle reads are
  // left unset. `vertex_back` is empty when no triangle faces away.
  std::vector<Rgb> vertex_front;
  std::vector<Rgb> vertex_back;
  // none: per material, its unlit colour kd, then its layers (the diffuse layer kd).
  std::vector<Rgb> unlit;
};

struct Prepass {
  std::vector<MeshPrepass> meshes;
};

// Where the frame's pre-pass looks from and what it computes.
struct PrepassView {
  ShadingMode shading = ShadingMode::phong;
  bool two_sided = true;
  Vec3 eye;  // camera-relative, as the scene's positions
  PolygonMode polygons = PolygonMode::lecture;
  FlatPoint flat_point = FlatPoint::centroid;
};

// Runs the pass the shading mode needs (nothing for phong), lighting with the batch
// kernel when `lighting.kernel` is set (colour only), else the generic kernel with
// `lighting.layers`.
Prepass run_prepass(const Scene& scene, const PrepassView& view, const LightingSetup& lighting);

}  // namespace shadecast
