// SPDX-License-Identifier: Apache-2.0
#include "shade/features.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace shadecast {
namespace {

bool has_specular(const Material& m) { return m.ks.r != 0 || m.ks.g != 0 || m.ks.b != 0; }

const char* to_string(SpecularTerm s) {
  switch (s) {
    case SpecularTerm::none: return "none";
    case SpecularTerm::phong: return "phong";
    case SpecularTerm::blinn: return "blinn";
    case SpecularTerm::either: break;
  }
  return "either";
}

}  // namespace

EquationTerms FeatureSet::terms() const {
  EquationTerms t;
  t.specular = !specular ? SpecularTerm::none
               : specular_model == SpecularModel::phong ? SpecularTerm::phong
                                                        : SpecularTerm::blinn;
  t.radial = radial;
  t.cone = cone;
  return t;
}

FrameNeeds needs(const RenderSettings& s) {
  const bool interpolated = s.shading == ShadingMode::gouraud || s.shading == ShadingMode::phong;
  return {interpolated ? VertexNormals::always : VertexNormals::none, interpolated || s.aovs.z || s.aovs.p};
}

FeatureSet derive_features(const Scene& scene, const RenderSettings& d) {
  FeatureSet f;
  f.lights = scene.lights.size();
  for (const Light& l : scene.lights) {
    f.directional = f.directional || l.type == LightType::directional;
    f.point = f.point || l.type == LightType::point;
    f.spot = f.spot || l.type == LightType::spot;
    f.cone = f.cone || (l.type == LightType::spot && l.has_cone);
    f.radial = f.radial || (l.type != LightType::directional && !(l.a0 == 1 && l.a1 == 0 && l.a2 == 0));
  }
  f.compensated = f.lights > compensate_above;
  // Only materials some triangle uses count (Mesh::material_in_use, from the load).
  for (const Mesh& m : scene.meshes) {
    for (size_t i = 0; i < m.materials.size(); ++i) {
      const bool used = i >= m.material_in_use.size() || m.material_in_use[i];  // unprepared: assume used
      if (!used) continue;
      ++f.materials;
      f.specular = f.specular || has_specular(m.materials[i]);
    }
    f.textured = f.textured || m.textured;
  }
  for (const Sphere& s : scene.spheres) {
    ++f.materials;
    f.specular = f.specular || has_specular(s.material);
  }
  f.specular_model = d.specular_model;
  f.shading = d.shading;
  f.interpolation = d.interpolation;
  f.two_sided = d.two_sided;
  f.spheres = !scene.spheres.empty();
  f.supersample = d.supersample;
  f.aovs = d.aovs;
  return f;
}

KernelChoice choose_kernel(const FeatureSet& f, KernelRequest request) {
  KernelChoice k;
  k.shading = f.shading;
  if (request == KernelRequest::generic) {
    k.generic = true;
    k.why = "--kernel generic";
  } else if (f.layers()) {
    k.generic = true;
    k.why = "term or light layers asked for (--aov): only the generic kernel reports each share";
  } else {
    k.terms = f.terms();
    k.why = "specialised for the feature set";
  }
  return k;
}

std::string KernelChoice::name() const {
  if (generic) return "generic";
  // Flat and Gouraud light in the pre-pass, none only lights exact spheres: the
  // equation's terms still name what those evaluations keep.
  return fmt::format("{}<specular={}, {}, {}>", to_string(shading), to_string(terms.specular),
                     terms.radial ? "radial" : "no radial", terms.cone ? "cone" : "no cone");
}

std::string describe_features(const FeatureSet& f, const KernelChoice& k) {
  std::string out;
  auto line = [&](std::string_view key, const std::string& value) { out += fmt::format("{:<16}{}\n", key, value); };
  auto yes = [](bool b) { return b ? "yes" : "no"; };
  std::string types;
  for (auto [on, name] : {std::pair{f.directional, "directional"}, {f.point, "point"}, {f.spot, "spot"}})
    if (on) {
      if (!types.empty()) types += ", ";
      types += name;
    }
  line("light types", types.empty() ? "none" : types);
  // Each line says why, in the words of what is true (a "no" must not read as its cause).
  line("radial", f.radial ? "yes (some light's attenuation is not [1, 0, 0])"
                          : "no (every light's attenuation is [1, 0, 0])");
  line("spot cone", yes(f.cone));
  line("specular", fmt::format("{}, model {}", f.specular ? "yes (some material's ks is not 0)" : "no (ks = 0 everywhere)",
                               to_string(f.specular_model)));
  line("sums", f.compensated ? fmt::format("compensated (more than {} lights)", compensate_above) : std::string("plain"));
  line("materials", fmt::format("{} in use", f.materials));
  if (f.textured) line("textured", "yes (texture maps in use)");
  line("shading", fmt::format("{}, {} interpolation, {}", to_string(f.shading), to_string(f.interpolation),
                              f.two_sided ? "two-sided" : "one-sided"));
  line("supersample", fmt::format("{} x {}", f.supersample, f.supersample));
  line("aovs", to_string(f.aovs));
  line("kernel", fmt::format("{} ({})", k.name(), k.why));
  return out;
}

namespace {

nlohmann::ordered_json aov_names(const AovSet& a) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const AovInfo& info : aov_table)
    if (a.*info.flag) out.push_back(info.name);
  return out;
}

}  // namespace

// The feature set's fields by name (features.h), and the kernel.
std::string feature_set_json(const FeatureSet& f) {
  nlohmann::ordered_json light_types = nlohmann::ordered_json::array();
  for (auto [on, name] : {std::pair{f.directional, "directional"}, {f.point, "point"}, {f.spot, "spot"}})
    if (on) light_types.push_back(name);
  return nlohmann::ordered_json{{"lights", f.lights},
          {"light_types", light_types},
          {"radial", f.radial},
          {"cone", f.cone},
          {"compensated_sums", f.compensated},
          {"specular", f.specular},
          {"specular_model", to_string(f.specular_model)},
          {"materials", f.materials},
          {"shading", to_string(f.shading)},
          {"interpolation", to_string(f.interpolation)},
          {"two_sided", f.two_sided},
          {"spheres", f.spheres},
          {"supersample", f.supersample},
          {"aovs", aov_names(f.aovs)}}
      .dump();
}

}  // namespace shadecast
