# scene/: the inputs read and checked (JSON scene, OBJ + MTL, textures' files) into a const Scene.
# SPDX-License-Identifier: Apache-2.0
shadecast_plugin_abi(texture_plugin_abi SHADECAST_TEXTURE_PLUGIN_ABI
  src/scene/texture_plugin.h src/scene/texture_sampler.h src/scene/material.h src/scene/mesh.h
  src/base/padded_vector.h include/shadecast/base/vec3.h include/shadecast/base/index.h
  include/shadecast/base/named_values.h include/shadecast/scene/aovs.h include/shadecast/scene/render_settings.h)
add_library(shadecast_scene STATIC aovs.cpp corner_dedup.cpp lights.cpp mesh_generator.cpp mesh_loader.cpp
  mtl_reader.cpp obj_chunk_parser.cpp obj_phases.cpp obj_reader.cpp obj_scene.cpp scene_json.cpp normals.cpp normals_rule.cpp polygons.cpp
  render_settings.cpp scene.cpp scene_info.cpp scene_loader.cpp scene_overrides.cpp texture_plugin.cpp transform.cpp)
target_include_directories(shadecast_scene PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(shadecast_scene PUBLIC shadecast_base
  PRIVATE FastFloat::fast_float nlohmann_json::nlohmann_json)
set_target_properties(shadecast_scene PROPERTIES POSITION_INDEPENDENT_CODE ON)
