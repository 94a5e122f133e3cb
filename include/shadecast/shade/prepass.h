// The per-frame pre-pass, what a rasterizer's vertex stage does: flat shading's one
// intensity per triangle and Gouraud shading's intensity per vertex, each computed once
// per frame in parallel before any pixel, so that per pixel flat is a lookup and
// Gouraud an interpolation of three colours (cheaper than Phong, as the lecture says).
#pragma once

#include <vector>

#include "shadecast/shade/layers.h"
#include "shadecast/scene/scene.h"
#include "shadecast/shade/shading_kernel.h"

namespace shadecast {

// Each item (face or vertex) holds `stride` values: its colour, then its layers
// (layers.h). Item i's colour is at [i * stride].
struct MeshPrepass {
  size_t stride = 1;
  // flat: per triangle, lit at its centroid with its face normal on the side the eye
  // sees (the two-sided rule).
  std::vector<Rgb> face;
  // gouraud: per vertex, lit with the vertex normal. With the two-sided rule a vertex
  // shared by triangles that face the eye and triangles that face away needs both
  // sides; `vertex_back` (lit with -N) is filled, for every vertex, only when some
  // triangle of the mesh faces away (eager rather than lazy: one branch-free parallel
  // pass, and open meshes seen from one side pay nothing).
  std::vector<Rgb> vertex_front;
  std::vector<Rgb> vertex_back;
};

struct Prepass {
  std::vector<MeshPrepass> meshes;
};

// Runs the pass the scene's shading mode needs (nothing for none and phong), with the
// layers `layers` asks for. With a batch kernel (the specialised path, no layers) the
// items are lit 16 at a time by it; the values are the same bits.
Prepass run_prepass(const Scene& scene, const LayerSet& layers = {}, BatchKernel kernel = nullptr);

}  // namespace shadecast
