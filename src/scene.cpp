#include "shadecast/scene.h"

#include <cmath>

#include <fmt/format.h>

#include "shadecast/error.h"
#include "shadecast/mesh_loader.h"
#include "shadecast/normals.h"
#include "shadecast/transform.h"

namespace shadecast {

size_t Scene::triangle_count() const {
  size_t n = 0;
  for (const Mesh& m : meshes) n += m.triangles.size();
  return n;
}

Scene prepare_scene(SceneDesc desc) {
  Scene scene;
  scene.camera = Camera::from(desc.camera);
  scene.lights = prepare_lights(desc.lights);
  for (const ObjectDesc& o : desc.objects) {
    if (o.kind == ObjectDesc::Kind::mesh) {
      Mesh mesh = load_obj(o.mesh_path);
      if (o.material) {
        // An override replaces every material of the mesh.
        mesh.materials.assign(1, *o.material);
        std::fill(mesh.material_ids.begin(), mesh.material_ids.end(), 0u);
      }
      apply_transform(o.transform, mesh);
      prepare_mesh(mesh);
      scene.meshes.push_back(std::move(mesh));
    } else {
      const TransformDesc& t = o.transform;
      const float s = std::fabs(t.scale.x);
      if (std::fabs(t.scale.y) != s || std::fabs(t.scale.z) != s)
        throw InputError(fmt::format("{}: {}.transform.scale: a sphere needs a uniform scale",
                                     desc.path, o.field));
      const Transform tf = Transform::from(t);
      scene.spheres.push_back({tf.point(o.center), o.radius * s, o.material.value_or(Material{})});
    }
  }
  scene.desc = std::move(desc);
  return scene;
}

}  // namespace shadecast
