// SPDX-License-Identifier: Apache-2.0
// Scene file reader. Strict on purpose: a typo in a key or a wrong type is reported,
// never silently defaulted, since a renderer that prints trusted numbers must know it
// rendered the scene the user meant.
#include "scene/scene_loader.h"

#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <set>
#include <unordered_map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "shadecast/base/error.h"
#include "base/input_file.h"

namespace shadecast {

using nlohmann::json;

const char* to_string(LightType t) {
  switch (t) {
    case LightType::point: return "point";
    case LightType::directional: return "directional";
    case LightType::spot: return "spot";
  }
  return "?";
}

namespace {

// Reads one JSON value with the file and the field's path at hand, so every error
// says where it is.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw InputError(fmt::format("{}: {}: {}", file_, field, what));
  }

  void require_object(const json& j, const std::string& field) const {
    if (!j.is_object()) fail(field, fmt::format("must be an object, not {}", j.type_name()));
  }

  // Refuses any key not in `allowed`, so that a typo ("postion") is an error.
  void only_keys(const json& j, const std::string& field,
                 std::initializer_list<const char*> allowed) const {
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool known = false;
      std::string list;
      for (const char* a : allowed) {
        known = known || it.key() == a;
        list += list.empty() ? a : fmt::format(", {}", a);
      }
      if (!known)
        fail(join(field, it.key()), fmt::format("unknown key (expected one of: {})", list));
    }
  }

  // An object that may hold only `allowed` keys (require_object, then only_keys).
  const json& object_of(const json& j, const std::string& field, std::initializer_list<const char*> allowed) const {
    require_object(j, field);
    only_keys(j, field, allowed);
    return j;
  }

  const json& required(const json& j, const std::string& field, const char* key) const {
    auto it = j.find(key);
    if (it == j.end()) fail(join(field, key), "is required");
    return *it;
  }

  float number(const json& j, const std::string& field) const {
    if (!j.is_number()) fail(field, fmt::format("must be a number, not {}", j.type_name()));
    const double d = j.get<double>();
    const float f = static_cast<float>(d);
    if (!std::isfinite(d) || !std::isfinite(f))
      fail(field, fmt::format("must be a finite number within float's range, +-3.4e38 (got {:g})", d));
    // A non-zero value float rounds to 0 would be reported and used as 0.
    if (f == 0 && d != 0)
      fail(field, fmt::format("{:g} is below float's smallest value (1.4e-45) and would be read as 0", d));
    return f;
  }

  float non_negative(const json& j, const std::string& field) const {
    const float f = number(j, field);
    if (f < 0) fail(field, fmt::format("must be >= 0 (got {})", f));
    return f;
  }

  int positive_int(const json& j, const std::string& field, int max) const {
    // A whole number beyond 64 bits (2^64) is stored as a double, and one over 2^63 as
    // unsigned: both are out of range, not "not an integer", and never wrapped.
    const bool huge = (j.is_number_float() && std::abs(j.get<double>()) >= 0x1p63) ||
                      (j.is_number_unsigned() && j.get<unsigned long long>() > unsigned(max));
    if (huge) fail(field, fmt::format("must be in [1, {}] (got {})", max, j.dump()));
    if (!j.is_number_integer()) fail(field, fmt::format("must be an integer, not {}", j.type_name()));
    const auto v = j.get<long long>();
    if (v < 1 || v > max) fail(field, fmt::format("must be in [1, {}] (got {})", max, v));
    return static_cast<int>(v);
  }

  bool boolean(const json& j, const std::string& field) const {
    if (!j.is_boolean()) fail(field, fmt::format("must be true or false, not {}", j.type_name()));
    return j.get<bool>();
  }

  std::string string(const json& j, const std::string& field) const {
    if (!j.is_string()) fail(field, fmt::format("must be a string, not {}", j.type_name()));
    return j.get<std::string>();
  }

  void array_of(const json& j, const std::string& field, size_t n) const {
    if (!j.is_array() || j.size() != n)
      fail(field, fmt::format("must be an array of {} numbers", n));
  }

  Vec3 vec3(const json& j, const std::string& field) const {
    array_of(j, field, 3);
    return {number(j[0], index(field, 0)), number(j[1], index(field, 1)),
            number(j[2], index(field, 2))};
  }

  // A point, kept in double (SceneDesc's points are DVec3).
  DVec3 point(const json& j, const std::string& field) const {
    array_of(j, field, 3);
    DVec3 p;
    double* c[3] = {&p.x, &p.y, &p.z};
    for (size_t i = 0; i < 3; ++i) {
      number(j[i], index(field, i));  // checks type and float range
      *c[i] = j[i].get<double>();
    }
    return p;
  }

  Vec3 direction(const json& j, const std::string& field) const {
    const Vec3 v = vec3(j, field);
    // Squared length in double: a direction like [1e-30, 0, 0] is tiny but usable.
    const double len2 = double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z;
    if (!(len2 > 0)) fail(field, "must not be the zero vector");
    return v;
  }

  Rgb rgb(const json& j, const std::string& field) const {
    array_of(j, field, 3);
    return {non_negative(j[0], index(field, 0)), non_negative(j[1], index(field, 1)),
            non_negative(j[2], index(field, 2))};
  }

  static std::string join(const std::string& field, const std::string& key) {
    return field.empty() ? key : field + "." + key;
  }
  static std::string index(const std::string& field, size_t i) {
    return fmt::format("{}[{}]", field, i);
  }

 private:
  std::string file_;
};

CameraDesc read_camera(const Reader& r, const json& j, const std::string& f) {
  r.require_object(j, f);
  r.only_keys(j, f, {"position", "look_at", "up", "fov_y", "width", "height"});
  CameraDesc c;  // a key left out keeps its default (render_settings.h; docs/scene-format.md, "Camera")
  if (j.contains("position")) c.position = r.point(j["position"], f + ".position");
  if (j.contains("look_at")) c.look_at = r.point(j["look_at"], f + ".look_at");
  if (j.contains("up")) c.up = r.direction(j["up"], f + ".up");
  if (j.contains("fov_y")) c.fov_y = r.number(j["fov_y"], f + ".fov_y");
  if (!(c.fov_y > 0 && c.fov_y < 180))
    r.fail(f + ".fov_y", fmt::format("must be in (0, 180) degrees (got {})", c.fov_y));
  if (j.contains("width")) c.width = r.positive_int(j["width"], f + ".width", max_image_side);
  if (j.contains("height")) c.height = r.positive_int(j["height"], f + ".height", max_image_side);

  const DVec3 fwd = c.look_at - c.position;
  if (!(fwd.x != 0 || fwd.y != 0 || fwd.z != 0)) r.fail(f + ".look_at", "must differ from " + f + ".position");
  // right = normalize(cross(fwd, up)) in the spec's camera: it must exist. In double
  // (unit_vector), so that huge or tiny coordinates are not taken for parallel vectors.
  const Vec3 right = cross(unit_vector(fwd), unit_vector(c.up));
  if (!(dot(right, right) > 1e-12f))
    r.fail(f + ".up", "is parallel to the view direction (look_at - position)");
  return c;
}

Material read_material(const Reader& r, const json& j, const std::string& f, Material base) {
  r.require_object(j, f);
  r.only_keys(j, f, {"ka", "kd", "ks", "ns"});
  if (j.contains("ka")) base.ka = r.rgb(j["ka"], f + ".ka");
  if (j.contains("kd")) base.kd = r.rgb(j["kd"], f + ".kd");
  if (j.contains("ks")) base.ks = r.rgb(j["ks"], f + ".ks");
  if (j.contains("ns")) base.ns = r.non_negative(j["ns"], f + ".ns");
  return base;
}

TransformDesc read_transform(const Reader& r, const json& j, const std::string& f) {
  r.require_object(j, f);
  r.only_keys(j, f, {"translate", "rotate_deg", "scale"});
  TransformDesc t;
  if (j.contains("translate")) t.translate = r.point(j["translate"], f + ".translate");
  if (j.contains("rotate_deg")) {
    const std::string rf = f + ".rotate_deg";
    const json& rj = r.object_of(j["rotate_deg"], rf, {"axis", "angle"});
    t.rotate_axis = r.direction(r.required(rj, rf, "axis"), rf + ".axis");
    t.rotate_deg = r.number(r.required(rj, rf, "angle"), rf + ".angle");
  }
  if (j.contains("scale")) {
    const json& sj = j["scale"];
    const std::string sf = f + ".scale";
    t.scale = sj.is_number() ? Vec3{1, 1, 1} * r.number(sj, sf) : r.vec3(sj, sf);
    if (t.scale.x == 0 || t.scale.y == 0 || t.scale.z == 0)
      r.fail(sf, "must not be 0 along any axis (it would flatten the object)");
  }
  return t;
}

ObjectDesc read_object(const Reader& r, const json& j, const std::string& f,
                       const std::filesystem::path& scene_dir) {
  r.require_object(j, f);
  r.only_keys(j, f, {"mesh", "sphere", "material", "transform"});
  ObjectDesc o;
  o.field = f;
  const bool has_mesh = j.contains("mesh"), has_sphere = j.contains("sphere");
  if (has_mesh == has_sphere) r.fail(f, "needs exactly one of \"mesh\" or \"sphere\"");
  if (has_mesh) {
    o.kind = ObjectDesc::Kind::mesh;
    const std::string rel = r.string(j["mesh"], f + ".mesh");
    if (rel.empty()) r.fail(f + ".mesh", "must not be empty");
    o.mesh_path = (scene_dir / rel).lexically_normal().string();
  } else {
    o.kind = ObjectDesc::Kind::sphere;
    const std::string sf = f + ".sphere";
    const json& sj = r.object_of(j["sphere"], sf, {"center", "radius"});
    o.center = r.point(r.required(sj, sf, "center"), sf + ".center");
    o.radius = r.number(r.required(sj, sf, "radius"), sf + ".radius");
    if (!(o.radius > 0)) r.fail(sf + ".radius", fmt::format("must be > 0 (got {})", o.radius));
  }
  if (j.contains("material"))
    o.material = read_material(r, j["material"], f + ".material", Material{});
  if (j.contains("transform")) o.transform = read_transform(r, j["transform"], f + ".transform");
  return o;
}

LightDesc read_light(const Reader& r, const json& j, const std::string& f) {
  r.require_object(j, f);
  LightDesc l;
  const std::string type = r.string(r.required(j, f, "type"), f + ".type");
  if (type == "point") {
    l.type = LightType::point;
    r.only_keys(j, f, {"type", "name", "position", "color", "attenuation"});
  } else if (type == "directional") {
    l.type = LightType::directional;
    r.only_keys(j, f, {"type", "name", "direction", "color"});
  } else if (type == "spot") {
    l.type = LightType::spot;
    r.only_keys(j, f,
                {"type", "name", "position", "direction", "cutoff_deg", "exponent", "color",
                 "attenuation"});
  } else {
    r.fail(f + ".type", fmt::format("unknown light type \"{}\" (expected point, directional or spot)", type));
  }
  if (j.contains("name")) l.name = r.string(j["name"], f + ".name");
  l.color = r.rgb(r.required(j, f, "color"), f + ".color");
  if (l.type != LightType::directional)
    l.position = r.point(r.required(j, f, "position"), f + ".position");
  if (l.type != LightType::point)
    l.direction = r.direction(r.required(j, f, "direction"), f + ".direction");
  if (l.type != LightType::directional && j.contains("attenuation")) {
    const std::string af = f + ".attenuation";
    r.array_of(j["attenuation"], af, 3);
    for (size_t i = 0; i < 3; ++i)
      l.attenuation[i] = r.non_negative(j["attenuation"][i], Reader::index(af, i));
    if (l.attenuation[0] == 0 && l.attenuation[1] == 0 && l.attenuation[2] == 0)
      r.fail(af, "a0, a1 and a2 are all 0: 1/(a0 + a1 d + a2 d^2) is undefined");
  }
  if (l.type == LightType::spot) {
    l.cutoff_deg = r.number(r.required(j, f, "cutoff_deg"), f + ".cutoff_deg");
    // Any half-angle in (0, 180]: the lecture sets no limit (OpenGL's (0, 90] or 180 is
    // an API choice); 180 is "no cone".
    if (!(l.cutoff_deg > 0 && l.cutoff_deg <= 180))
      r.fail(f + ".cutoff_deg", fmt::format("must be in (0, 180] (got {})", l.cutoff_deg));
    if (j.contains("exponent")) l.exponent = r.non_negative(j["exponent"], f + ".exponent");
  }
  return l;
}

std::pair<size_t, size_t> line_and_column(const std::string& text, size_t byte) {
  size_t line = 1, col = 1;
  for (size_t i = 0; i + 1 < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

// Where each object's keys are while the JSON is parsed: a key seen twice in one
// object is refused (nlohmann keeps the last one silently), named with its path.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(const std::string& path) : path_(path) {}

  bool operator()(int, json::parse_event_t event, const json& parsed) {
    using E = json::parse_event_t;
    if (event == E::object_start || event == E::array_start) {
      frames_.push_back({event == E::array_start, 0, {}, {}});
    } else if (event == E::object_end || event == E::array_end) {
      frames_.pop_back();
      element_done();
    } else if (event == E::key) {
      Frame& f = frames_.back();
      f.key = parsed.get<std::string>();
      if (!f.keys.insert(f.key).second)
        throw InputError(fmt::format("{}: {}: duplicate key (each key may appear once in an object)", path_,
                                     field()));
    } else if (event == E::value) {
      element_done();
    }
    return true;
  }

 private:
  struct Frame {
    bool array;
    size_t index;
    std::string key;
    std::set<std::string> keys;
  };
  void element_done() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }
  // "lights[1].color": the keys and indices from the top down to the current key.
  std::string field() const {
    std::string out;
    for (const Frame& f : frames_)
      out += f.array ? fmt::format("[{}]", f.index) : (out.empty() ? "" : ".") + f.key;
    return out;
  }
  const std::string& path_;
  std::vector<Frame> frames_;
};

// `normals`: "obj", "all", "faces", or a crease angle in degrees (normals_rule.h).
NormalsRule read_normals_rule(const Reader& r, const json& j) {
  const std::string expected = normals_rule_expected();
  if (j.is_number()) {
    const float deg = r.number(j, "normals");
    if (!(deg > 0 && deg < 180)) r.fail("normals", fmt::format("a crease angle must be in (0, 180) degrees (got {})", deg));
    return {NormalsRule::Kind::crease, deg};
  }
  if (!j.is_string()) r.fail("normals", fmt::format("must be {}", expected));
  const std::optional<NormalsRule> rule = parse_normals_rule(j.get<std::string>());
  if (!rule || rule->kind == NormalsRule::Kind::crease)
    r.fail("normals", fmt::format("unknown rule \"{}\" (expected {})", j.get<std::string>(), expected));
  return *rule;
}

json parse_json(const std::string& text, const std::string& path) {
  // nlohmann stops at a NUL byte as at the end of the text and accepts what came
  // before; JSON text holds none (a string must escape it), so it is refused.
  if (const size_t nul = text.find('\0'); nul != std::string::npos) {
    auto [line, col] = line_and_column(text, nul + 1);
    throw InputError(fmt::format("{}:{}:{}: a NUL byte: JSON text holds none (a binary or truncated file?)", path,
                                 line, col));
  }
  json root;
  try {
    root = json::parse(text, DuplicateKeyCheck(path));
  } catch (const json::parse_error& e) {
    auto [line, col] = line_and_column(text, e.byte);
    std::string what = e.what();
    // nlohmann's message is "[json.exception.parse_error.101] parse error at line L,
    // column C: <reason>"; keep the reason, we say where ourselves.
    const auto colon = what.find(": ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
    throw InputError(fmt::format("{}:{}:{}: invalid JSON: {}", path, line, col, what));
  } catch (const json::exception& e) {
    // Not a syntax error but a value JSON cannot hold here (a number beyond double's
    // range, "1e400"): nlohmann reports no position for those.
    std::string what = e.what();
    const auto bracket = what.find("] ");
    if (bracket != std::string::npos) what = what.substr(bracket + 2);
    throw InputError(fmt::format("{}: invalid JSON: {}", path, what));
  }
  return root;
}

std::string read_text(const std::string& path, const char* what) {
  return read_input_file(path, what, max_scene_file_bytes);
}

}  // namespace

SceneDesc parse_scene(const std::string& text, const std::string& path) {
  const json root = parse_json(text, path);
  Reader r(path);
  r.require_object(root, "(top level)");
  // "$schema" is how editors find a file's JSON schema (docs/scene.schema.json): taken,
  // and not read.
  r.only_keys(root, "",
              {"$schema", "camera", "shading", "specular_model", "interpolation", "polygons", "flat_point",
               "texture_filter", "two_sided", "supersample", "ambient", "background", "objects", "lights", "normals"});

  SceneDesc s;
  s.path = path;
  s.settings.camera = read_camera(r, r.required(root, "", "camera"), "camera");
  // A setting named by one of its values (its table: shadecast/base/named_values.h).
  auto choice = [&](const char* key, auto& out) {
    if (!root.contains(key)) return;
    using E = std::remove_reference_t<decltype(out)>;
    const std::string v = r.string(root[key], key);
    const std::optional<E> m = value_named<E>(v);
    if (!m) r.fail(key, unknown_name<E>(v));
    out = *m;
  };
  choice("shading", s.settings.shading);
  choice("specular_model", s.settings.specular_model);
  choice("interpolation", s.settings.interpolation);
  choice("polygons", s.settings.polygons);
  choice("flat_point", s.settings.flat_point);
  choice("texture_filter", s.settings.texture_filter);
  if (root.contains("normals")) s.normals = read_normals_rule(r, root["normals"]);
  if (root.contains("two_sided")) s.settings.two_sided = r.boolean(root["two_sided"], "two_sided");
  if (root.contains("supersample"))
    s.settings.supersample = r.positive_int(root["supersample"], "supersample", max_supersample);
  if (root.contains("ambient")) s.ambient = r.rgb(root["ambient"], "ambient");
  if (root.contains("background")) s.background = r.rgb(root["background"], "background");

  const json& objects = r.required(root, "", "objects");
  if (!objects.is_array()) r.fail("objects", "must be an array");
  if (objects.empty()) r.fail("objects", "must name at least one object");
  const auto dir = std::filesystem::path(path).parent_path();
  for (size_t i = 0; i < objects.size(); ++i)
    s.objects.push_back(read_object(r, objects[i], Reader::index("objects", i), dir));

  const json& lights = r.required(root, "", "lights");
  if (!lights.is_array()) r.fail("lights", "must be an array");
  for (size_t i = 0; i < lights.size(); ++i) {
    const std::string f = Reader::index("lights", i);
    s.lights.push_back(read_light(r, lights[i], f));
    // A light names its EXR layer (light.<name>.R): keep names to characters every EXR
    // tool and shell takes, and unique (an unnamed light is named by its index).
    const std::string& name = s.lights.back().name;
    if (lights[i].contains("name")) {
      if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") != std::string::npos)
        r.fail(f + ".name", fmt::format("\"{}\" may only hold letters, digits, '_' and '-'", name));
      // OpenEXR truncates a channel name to 255 bytes, which would merge two lights'
      // layers: refused rather than shortened, so the layer is the name the user gave.
      if (name.size() > max_light_name_length)
        r.fail(f + ".name", fmt::format("is {} characters long; at most {} fit an EXR channel name (light.<name>.R, "
                                        "255 bytes)", name.size(), max_light_name_length));
    }
  }
  std::unordered_map<std::string, size_t> named;
  for (size_t i = 0; i < s.lights.size(); ++i) {
    const std::string name = s.lights[i].name.empty() ? std::to_string(i) : s.lights[i].name;
    auto [it, fresh] = named.try_emplace(name, i);
    if (!fresh)
      r.fail(Reader::index("lights", i) + ".name",
             fmt::format("\"{}\" is already the name of lights[{}]", name, it->second));
  }
  return s;
}

SceneDesc load_scene(const std::string& path) { return parse_scene(read_text(path, "scene file"), path); }

std::vector<CameraDesc> parse_cameras(const std::string& text, const std::string& path) {
  const json root = parse_json(text, path);
  Reader r(path);
  if (!root.is_array() || root.empty()) r.fail("(top level)", "must be a non-empty array of cameras");
  std::vector<CameraDesc> cameras;
  for (size_t i = 0; i < root.size(); ++i) cameras.push_back(read_camera(r, root[i], Reader::index("", i)));
  return cameras;
}

std::vector<CameraDesc> load_cameras(const std::string& path) {
  return parse_cameras(read_text(path, "camera file"), path);
}

}  // namespace shadecast
