#include "shadecast/scene/render_settings.h"

#include <cstdint>

namespace shadecast {

const char* to_string(ShadingMode m) {
  switch (m) {
    case ShadingMode::none: return "none";
    case ShadingMode::flat: return "flat";
    case ShadingMode::gouraud: return "gouraud";
    case ShadingMode::phong: return "phong";
  }
  return "?";
}
const char* to_string(SpecularModel m) { return m == SpecularModel::phong ? "phong" : "blinn"; }
const char* to_string(Interpolation m) {
  return m == Interpolation::perspective ? "perspective" : "screen";
}
const char* to_string(PolygonMode m) { return m == PolygonMode::lecture ? "lecture" : "triangles"; }
const char* to_string(FlatPoint m) { return m == FlatPoint::centroid ? "centroid" : "first_vertex"; }
std::optional<ShadingMode> parse_shading_mode(const std::string& s) {
  for (auto m : {ShadingMode::none, ShadingMode::flat, ShadingMode::gouraud, ShadingMode::phong})
    if (s == to_string(m)) return m;
  return std::nullopt;
}
std::optional<SpecularModel> parse_specular_model(const std::string& s) {
  for (auto m : {SpecularModel::phong, SpecularModel::blinn})
    if (s == to_string(m)) return m;
  return std::nullopt;
}

std::optional<PolygonMode> parse_polygon_mode(const std::string& s) {
  for (auto m : {PolygonMode::lecture, PolygonMode::triangles})
    if (s == to_string(m)) return m;
  return std::nullopt;
}
std::optional<FlatPoint> parse_flat_point(const std::string& s) {
  for (auto m : {FlatPoint::centroid, FlatPoint::first_vertex})
    if (s == to_string(m)) return m;
  return std::nullopt;
}

Crop tile_of(int width, int height, int i, int n) {
  const auto row = [&](int k) { return int(int64_t(height) * k / n); };
  return {0, row(i), width, row(i + 1)};
}

}  // namespace shadecast
