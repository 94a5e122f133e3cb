// SPDX-License-Identifier: Apache-2.0
// The feature set: what a prepared scene and a render's settings actually use, derived
// per frame (cheaply: its costly inputs, such as the materials in use, are found once at
// load, Mesh::material_in_use), and the kernel chosen for it. A scene with only directional
// lights does not pay for radial attenuation, one without a cone does not test one, a
// diffuse-only scene evaluates no power (docs/kernels.md). `shadecast info` and
// `render --stats` print both.
#pragma once

#include <string>

#include "shadecast/scene/render_settings.h"
#include "shade/lighting.h"
#include "scene/scene.h"

namespace shadecast {

struct FeatureSet {
  // Lights.
  size_t lights = 0;
  bool directional = false, point = false, spot = false;  // types present
  bool radial = false;  // a point or spot light with attenuation other than [1, 0, 0]
  bool cone = false;    // a spot light with a cone (cutoff < 180)
  bool compensated = false;  // more than compensate_above lights: compensated sums
  // Materials (of the triangles and spheres there are).
  bool specular = false;  // some material has ks != 0
  size_t materials = 0;   // distinct materials in use
  bool textured = false;  // some material in use has a texture map (the textured tile loop)
  // Shading.
  SpecularModel specular_model = SpecularModel::phong;
  ShadingMode shading = ShadingMode::phong;
  Interpolation interpolation = Interpolation::perspective;
  bool two_sided = true;
  bool spheres = false;
  int supersample = 1;
  // Output.
  AovSet aovs;

  // The per-term and per-light layers need the generic kernel (it reports each light's
  // share as it adds it); the specialised kernels sum and nothing else.
  bool layers() const { return aovs.any_term() || aovs.lights; }
  // The equation's terms this scene needs: what a specialised kernel keeps.
  EquationTerms terms() const;
};

FeatureSet derive_features(const Scene& scene, const RenderSettings& settings);

// What a frame's settings make it read of the scene, decided here once: scene
// preparation keeps vertex normals only where a frame reads them (prepare_scene), and
// the frame plan (trace/frame_plan.h) checks the scene has them and asks Embree for a
// hit's point only where it is read.
struct FrameNeeds {
  // Gouraud and Phong interpolate vertex normals; flat and none read face normals only.
  VertexNormals vertex_normals = VertexNormals::always;
  // A triangle hit's (t, u, v): Gouraud and Phong interpolate with its barycentrics, the
  // Z and P AOVs store it (and maps look up at it: FeatureSet::textured, from the scene).
  // Flat and none otherwise read only which triangle was hit.
  bool hit_point = true;
};
FrameNeeds needs(const RenderSettings& settings);

struct KernelChoice {
  bool generic = false;
  ShadingMode shading = ShadingMode::phong;
  EquationTerms terms = all_terms;
  std::string why;  // one line: why this kernel

  // e.g. "phong<specular=blinn, radial, no cone>" or "generic".
  std::string name() const;
};

KernelChoice choose_kernel(const FeatureSet& f, KernelRequest request = KernelRequest::automatic);

// The feature set and the kernel as lines of "key   value" text.
std::string describe_features(const FeatureSet& f, const KernelChoice& k);
// The same fields by name as a JSON object (`render --stats-json`'s "features", Python's
// render_with_stats()[1]["features"]).
std::string feature_set_json(const FeatureSet& f);

}  // namespace shadecast
