// SPDX-License-Identifier: Apache-2.0
// A camera's and lights' scene-format text (docs/scene-format.md), every number in its
// shortest exact form (fmt's "{}"), so reading the text back gives the values bit for
// bit: what `shadecast scene` writes for a bare OBJ (obj_scene.h) and what the library's
// Scene::camera_json and lights_json give (api/shadecast.cpp).
#pragma once

#include <string>
#include <vector>

#include "shadecast/scene/render_settings.h"
#include "scene/scene_desc.h"

namespace shadecast {

std::string json_vec(DVec3 v);
std::string json_vec(Vec3 v);
std::string json_rgb(Rgb c);

// {"position": ..., "look_at": ..., "up": ..., "fov_y": ..., "width": ..., "height": ...}
std::string camera_json(const CameraDesc& c);

// A light with the keys its type takes (scene_loader.cpp's read_light refuses others),
// its name where the scene gave one (else its layer is named by its index).
std::string light_json(const LightDesc& l);

// [light, light, ...] on one line.
std::string lights_json(const std::vector<LightDesc>& lights);

}  // namespace shadecast
