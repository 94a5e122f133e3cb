// SPDX-License-Identifier: Apache-2.0
// The enums' tables (shadecast/base/named_values.h) against what is written outside the
// code: the scene schema (docs/scene.schema.json: each key's `enum` in the table's
// order, its `default` the struct's default, its bounds the code's), the Python stub
// (python/shadecast/__init__.pyi: every render option a keyword of render(),
// render_with_stats() and validate(), a named one typed Literal[...] of its table's
// names) and the format's page (docs/scene-format.md: the camera's defaults). A name,
// default or bound changed on one side only fails here.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "options/render_options.h"
#include "scene/normals_rule.h"
#include "scene/scene_desc.h"
#include "shadecast/io/image.h"

using namespace shadecast;
using nlohmann::json;

namespace {

std::string source_text(const std::string& relative) {
  std::ifstream in(std::string(SHADECAST_SOURCE_DIR) + "/" + relative);
  REQUIRE(in);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const json& schema() {
  static const json s = json::parse(source_text("docs/scene.schema.json"));
  return s;
}

template <class E>
std::vector<std::string> names() {
  std::vector<std::string> out;
  for (const NamedValue<E>& n : table_of<E>()) out.push_back(n.name);
  return out;
}

// A top-level key of the schema naming an E: its values and its default.
template <class E>
void check_key(const char* key, E default_value) {
  INFO(key);
  const json& p = schema()["properties"][key];
  CHECK(p["enum"].get<std::vector<std::string>>() == names<E>());
  CHECK(p["default"].get<std::string>() == name_of(default_value));
}

std::vector<double> vec(const json& j) { return j.get<std::vector<double>>(); }

}  // namespace

TEST_CASE("the schema's names and defaults are the tables'", "[value_tables]") {
  const RenderSettings s;
  check_key("shading", s.shading);
  check_key("specular_model", s.specular_model);
  check_key("interpolation", s.interpolation);
  check_key("polygons", s.polygons);
  check_key("flat_point", s.flat_point);
  check_key("texture_filter", s.texture_filter);

  const json& normals = schema()["properties"]["normals"];
  CHECK(normals["oneOf"][0]["enum"].get<std::vector<std::string>>() == names<NormalsRule::Kind>());
  CHECK(normals["default"].get<std::string>() == to_string(SceneDesc{}.normals));
  CHECK(normals["oneOf"][1]["exclusiveMinimum"] == 0);
  CHECK(normals["oneOf"][1]["exclusiveMaximum"] == 180);

  const json& p = schema()["properties"];
  CHECK(p["two_sided"]["default"].get<bool>() == s.two_sided);
  CHECK(p["supersample"]["default"].get<int>() == s.supersample);
  CHECK(p["supersample"]["minimum"].get<int>() == 1);
  CHECK(p["supersample"]["maximum"].get<int>() == max_supersample);
  CHECK(schema()["$defs"]["side"]["minimum"].get<int>() == 1);
  CHECK(schema()["$defs"]["side"]["maximum"].get<int>() == max_image_side);
}

TEST_CASE("the schema's camera, material and light defaults are the structs'", "[value_tables]") {
  const json& camera = schema()["$defs"]["camera"]["properties"];
  const CameraDesc c;
  CHECK(vec(camera["position"]["default"]) == std::vector<double>{c.position.x, c.position.y, c.position.z});
  CHECK(vec(camera["look_at"]["default"]) == std::vector<double>{c.look_at.x, c.look_at.y, c.look_at.z});
  CHECK(vec(camera["up"]["default"]) == std::vector<double>{c.up.x, c.up.y, c.up.z});
  CHECK(camera["fov_y"]["default"].get<double>() == c.fov_y);
  CHECK(camera["width"]["default"].get<int>() == c.width);
  CHECK(camera["height"]["default"].get<int>() == c.height);
  CHECK_FALSE(schema()["$defs"]["camera"].contains("required"));  // every key has its default

  // The scene file's material keys default to OpenGL's material (material.h), in float.
  const json& material = schema()["$defs"]["material"]["properties"];
  const Material m;
  auto rgb = [](const json& j) {
    const std::vector<double> v = vec(j);
    return std::vector<float>{float(v[0]), float(v[1]), float(v[2])};
  };
  CHECK(rgb(material["ka"]["default"]) == std::vector<float>{m.ka.r, m.ka.g, m.ka.b});
  CHECK(rgb(material["kd"]["default"]) == std::vector<float>{m.kd.r, m.kd.g, m.kd.b});
  CHECK(rgb(material["ks"]["default"]) == std::vector<float>{m.ks.r, m.ks.g, m.ks.b});
  CHECK(float(material["ns"]["default"].get<double>()) == m.ns);

  const LightDesc l;
  CHECK(rgb(schema()["$defs"]["attenuation"]["default"]) ==
        std::vector<float>{l.attenuation[0], l.attenuation[1], l.attenuation[2]});
  CHECK(float(schema()["$defs"]["spot_light"]["properties"]["exponent"]["default"].get<double>()) == l.exponent);
}

TEST_CASE("the format's page gives the camera's defaults", "[value_tables]") {
  const std::string page = source_text("docs/scene-format.md");
  const CameraDesc c;
  CHECK_THAT(page, Catch::Contains(fmt::format("| `position` | `[{:g}, {:g}, {:g}]` |", c.position.x, c.position.y,
                                               c.position.z)));
  CHECK_THAT(page, Catch::Contains(fmt::format("| `look_at` | `[{:g}, {:g}, {:g}]` |", c.look_at.x, c.look_at.y,
                                               c.look_at.z)));
  CHECK_THAT(page, Catch::Contains(fmt::format("| `up` | `[{:g}, {:g}, {:g}]` |", c.up.x, c.up.y, c.up.z)));
  CHECK_THAT(page, Catch::Contains(fmt::format("| `fov_y` | `{:g}` |", c.fov_y)));
  CHECK_THAT(page, Catch::Contains(fmt::format("| `width` | `{}` |", c.width)));
  CHECK_THAT(page, Catch::Contains(fmt::format("| `height` | `{}` |", c.height)));
}

namespace {

// The keyword-only parameters of the stub's `def NAME(...)`: "name: type" in order.
std::vector<std::pair<std::string, std::string>> keywords_of(const std::string& stub, const std::string& function) {
  const size_t begin = stub.find("def " + function + "(");
  REQUIRE(begin != std::string::npos);
  const size_t star = stub.find("    *,\n", begin), end = stub.find(") ->", begin);
  REQUIRE(star < end);
  std::vector<std::pair<std::string, std::string>> out;
  const std::regex parameter(R"(^    (\w+): (.*) = \.\.\.,$)");
  std::istringstream lines(stub.substr(star, end - star));
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_match(line, m, parameter)) out.emplace_back(m[1], m[2]);
  }
  return out;
}

// Literal["a", "b"] of the names in a value form "a|b".
std::string literal_of(const std::string& value_form) {
  std::vector<std::string> quoted;
  std::istringstream names(value_form);
  for (std::string name; std::getline(names, name, '|');) quoted.push_back(fmt::format("\"{}\"", name));
  return fmt::format("Literal[{}]", fmt::join(quoted, ", "));
}

}  // namespace

TEST_CASE("the Python stub's keywords are the render options' table", "[value_tables]") {
  const std::string stub = source_text("python/shadecast/__init__.pyi");
  for (const char* function : {"render", "render_with_stats", "validate"}) {
    INFO(function);
    // overrides= (scene keys, --set), render()'s exposure= (the preview's --exposure),
    // the table's options, then how the scene is read (--normals, --missing-textures:
    // load options, api::option_table's last rows).
    auto keywords = keywords_of(stub, function);
    const size_t n = render_options().size();
    if (std::string(function) != "validate") {
      REQUIRE(keywords.size() > 1);
      CHECK(keywords[1] == std::pair<std::string, std::string>{"exposure", "Optional[float]"});
      keywords.erase(keywords.begin() + 1);
    }
    REQUIRE(keywords.size() == n + 3);
    CHECK(keywords[0] == std::pair<std::string, std::string>{"overrides", "Optional[Dict[str, Any]]"});
    CHECK(keywords[n + 1] == std::pair<std::string, std::string>{
                                 "normals", "Union[None, " + literal_of(names_of<NormalsRule::Kind>("|", "|")) + ", float]"});
    CHECK(keywords[n + 2] == std::pair<std::string, std::string>{
                                 "missing_textures", "Optional[" + literal_of(names_of<MissingTextures>("|", "|")) + "]"});
    for (size_t i = 0; i < n; ++i) {
      const RenderOption& o = render_options()[i];
      std::string python_name = o.name;
      std::replace(python_name.begin(), python_name.end(), '-', '_');
      INFO(o.name);
      CHECK(keywords[i + 1].first == python_name);
      const std::string form = o.value_form;
      const std::string type = form.find('|') != std::string::npos ? literal_of(form)
                               : form.starts_with("INT")          ? "int"
                                                                  : "Names";
      CHECK(keywords[i + 1].second == "Optional[" + type + "]");
    }
  }
  // The codecs (render's exr_compression=).
  std::string codecs;
  for (const NamedValue<ExrCompression>& c : exr_compression_names) codecs += std::string(codecs.empty() ? "" : "|") + c.name;
  CHECK_THAT(stub, Catch::Contains("Compression = " + literal_of(codecs) + "\n"));
}

TEST_CASE("every table's names are distinct and its parser reads them back", "[value_tables]") {
  auto round_trip = [](auto e) {
    using E = decltype(e);
    std::vector<std::string> seen;
    for (const NamedValue<E>& n : table_of<E>()) {
      INFO(n.name);
      CHECK(std::count(seen.begin(), seen.end(), n.name) == 0);
      seen.push_back(n.name);
      CHECK(value_named<E>(n.name) == n.value);
      CHECK(std::string(name_of(n.value)) == n.name);
      CHECK(*n.help != '\0');
    }
    CHECK_FALSE(value_named<E>("no such name").has_value());
  };
  round_trip(ShadingMode{});
  round_trip(SpecularModel{});
  round_trip(Interpolation{});
  round_trip(PolygonMode{});
  round_trip(FlatPoint{});
  round_trip(TextureFilter{});
  round_trip(KernelRequest{});
  round_trip(NormalsRule::Kind{});
  round_trip(MissingTextures{});
  round_trip(ExrCompression{});
  CHECK(std::string(default_exr_compression) == "none");  // bench/targets' cheapest (image.h)
}
