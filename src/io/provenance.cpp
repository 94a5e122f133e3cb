// SPDX-License-Identifier: Apache-2.0
#include "io/provenance.h"

#include <algorithm>
#include <filesystem>
#include <system_error>

#include <fmt/format.h>

#include "base/arena_threads.h"
#include "base/content_hash.h"

namespace shadecast {
namespace {

std::string joined(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : separator) + s;
  return out;
}

// The first space-separated item (a setting, a file's hash) that differs, when both
// values have as many; else the whole values.
std::string first_difference(const std::string& found, const std::string& expected) {
  const auto items = [](const std::string& v) {
    std::vector<std::string> out;
    for (size_t b = 0; b <= v.size();) {
      const size_t e = std::min(v.find(' ', b), v.size());
      out.push_back(v.substr(b, e - b));
      b = e + 1;
    }
    return out;
  };
  const std::vector<std::string> f = items(found), e = items(expected);
  if (f.size() == e.size())
    for (size_t i = 0; i < f.size(); ++i)
      if (f[i] != e[i]) return fmt::format("\"{}\" (expected \"{}\")", f[i], e[i]);
  return fmt::format("\"{}\" (expected \"{}\")", found, expected);
}

}  // namespace

InputFiles input_files(const Scene& scene, const std::string& cameras_path, const std::string* scene_text) {
  InputFiles f;
  f.scene = scene.path;
  if (scene_text) f.scene_text = *scene_text;
  for (const Mesh& m : scene.meshes) {
    f.meshes.push_back(m.source);
    f.materials.insert(f.materials.end(), m.material_files.begin(), m.material_files.end());
  }
  for (const TextureFile& t : scene.textures) f.maps.push_back(t.path);
  // A map not found has no content to hash: its name, relative to its MTL as the MTL
  // writes it, so that the record does not depend on where the scene is mounted.
  for (const TextureFile& t : scene.missing_textures) {
    const std::filesystem::path map(t.path), relative = map.lexically_relative(std::filesystem::path(t.mtl).parent_path());
    f.missing_maps.push_back((relative.empty() ? map : relative).generic_string());
  }
  f.cameras = cameras_path;
  return f;
}

InputHashes hash_inputs(const InputFiles& f) {
  const auto hashed = [](const std::vector<std::string>& paths) {
    std::vector<std::string> out;
    for (const std::string& p : paths) out.push_back(sha256_of_file(p));
    return out;
  };
  InputHashes h;
  h.scene = f.scene_text ? sha256_of_text(*f.scene_text) : sha256_of_file(f.scene);
  h.meshes = hashed(f.meshes);
  h.materials = hashed(f.materials);
  h.maps = hashed(f.maps);
  h.missing_maps = f.missing_maps;
  if (!f.cameras.empty()) h.cameras = sha256_of_file(f.cameras);
  return h;
}

InputHashes hash_inputs(const Scene& scene, const std::string& cameras_path, const std::string* scene_text) {
  return hash_inputs(input_files(scene, cameras_path, scene_text));
}

PendingHashes hash_inputs_later(InputFiles files, int threads) {
  auto work = [files = std::move(files)] { return hash_inputs(files); };
  if (threads != 1 && arena_thread_limit() > 1) {
    try {
      return PendingHashes(std::async(std::launch::async, work).share());
    } catch (const std::system_error&) {
      // No thread to be had (a process limit): hashed when asked for, as below.
    }
  }
  return PendingHashes(std::async(std::launch::deferred, work).share());
}

std::string settings_text(const RenderSettings& s) {
  const CameraDesc& c = s.camera;
  // fmt's "{}" writes the shortest text that reads back as the same number.
  return fmt::format(
      "camera.position=[{},{},{}] camera.look_at=[{},{},{}] camera.up=[{},{},{}] camera.fov_y={} "
      "camera.width={} camera.height={} shading={} specular_model={} interpolation={} polygons={} "
      "flat_point={} texture_filter={} two_sided={} supersample={} aov={} kernel={} sample_offset=[{},{}]",
      c.position.x, c.position.y, c.position.z, c.look_at.x, c.look_at.y, c.look_at.z, c.up.x, c.up.y, c.up.z,
      c.fov_y, c.width, c.height, to_string(s.shading), to_string(s.specular_model), to_string(s.interpolation),
      to_string(s.polygons), to_string(s.flat_point), to_string(s.texture_filter), s.two_sided, s.supersample, to_string(s.aovs), to_string(s.kernel),
      s.sample_offset_x, s.sample_offset_y);
}

ImageMetadata provenance_metadata(const Provenance& p) {
  ImageMetadata m = {{"shadecast:version", p.version}, {"shadecast:scene_sha256", p.inputs.scene}};
  // An empty list is left out: OpenImageIO reads an empty string attribute as absent.
  if (!p.inputs.meshes.empty()) m.push_back({"shadecast:meshes_sha256", joined(p.inputs.meshes, " ")});
  if (!p.inputs.materials.empty()) m.push_back({"shadecast:materials_sha256", joined(p.inputs.materials, " ")});
  if (!p.inputs.cameras.empty()) m.push_back({"shadecast:cameras_sha256", p.inputs.cameras});
  if (!p.inputs.maps.empty()) m.push_back({"shadecast:maps_sha256", joined(p.inputs.maps, " ")});
  if (!p.inputs.missing_maps.empty()) m.push_back({"shadecast:maps_missing", joined(p.inputs.missing_maps, " ")});
  m.push_back({"shadecast:settings", settings_text(p.settings) + (p.preparation.empty() ? "" : " " + p.preparation)});
  if (p.frame) m.push_back({"shadecast:frame", std::to_string(*p.frame)});
  if (p.tile) m.push_back({"shadecast:tile", fmt::format("{}/{}", p.tile->first, p.tile->second)});
  m.push_back({"shadecast:bvh", p.bvh});
  return m;
}

const std::string* find_attribute(const ImageMetadata& m, const std::string& name) {
  const auto it = std::find_if(m.begin(), m.end(), [&](const ImageAttribute& a) { return a.name == name; });
  return it == m.end() ? nullptr : &it->value;
}

std::string provenance_difference(const ImageMetadata& expected, const ImageMetadata& found,
                                  const std::vector<std::string>& ignored) {
  const auto compared = [&](const std::string& name) {
    return name != informative_attribute && std::find(ignored.begin(), ignored.end(), name) == ignored.end();
  };
  for (const ImageAttribute& e : expected) {
    if (!compared(e.name)) continue;
    const std::string* f = find_attribute(found, e.name);
    if (!f) return fmt::format("has no {}", e.name);
    if (*f != e.value) return fmt::format("{}: {}", e.name, first_difference(*f, e.value));
  }
  for (const ImageAttribute& f : found)
    if (compared(f.name) && f.name.starts_with(provenance_attribute_prefix) && !find_attribute(expected, f.name))
      return fmt::format("has {} \"{}\" (expected none)", f.name, f.value);
  return "";
}

}  // namespace shadecast
