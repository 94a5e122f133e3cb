#include "shadecast/scene/render_settings.h"

#include <cstdint>
#include <initializer_list>
#include <utility>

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
const char* to_string(TextureFilter f) {
  switch (f) {
    case TextureFilter::trilinear: return "trilinear";
    case TextureFilter::bilinear: return "bilinear";
    case TextureFilter::no_mip: return "no_mip";
  }
  return "?";
}
namespace {
// The value among `values` whose to_string() is `s`.
template <class E>
std::optional<E> named(const std::string& s, std::initializer_list<E> values) {
  for (E m : values)
    if (s == to_string(m)) return m;
  return std::nullopt;
}
}  // namespace

std::optional<ShadingMode> parse_shading_mode(const std::string& s) {
  return named(s, {ShadingMode::none, ShadingMode::flat, ShadingMode::gouraud, ShadingMode::phong});
}
std::optional<SpecularModel> parse_specular_model(const std::string& s) {
  return named(s, {SpecularModel::phong, SpecularModel::blinn});
}
std::optional<Interpolation> parse_interpolation(const std::string& s) {
  return named(s, {Interpolation::perspective, Interpolation::screen});
}
std::optional<PolygonMode> parse_polygon_mode(const std::string& s) {
  return named(s, {PolygonMode::lecture, PolygonMode::triangles});
}
std::optional<FlatPoint> parse_flat_point(const std::string& s) {
  return named(s, {FlatPoint::centroid, FlatPoint::first_vertex});
}
std::optional<TextureFilter> parse_texture_filter(const std::string& s) {
  for (TextureFilter f : texture_filters)
    if (s == to_string(f)) return f;
  return std::nullopt;
}

Crop tile_of(int width, int height, int i, int n) {
  const auto row = [&](int k) { return int(int64_t(height) * k / n); };
  return {0, row(i), width, row(i + 1)};
}

}  // namespace shadecast
