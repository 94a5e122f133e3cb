// SPDX-License-Identifier: Apache-2.0
// The command line's render options by name (options/render_options.h), as the library's
// with_options and the Python module's keyword arguments give them: each sets what its
// option sets, with the command line's checks; the sizes against hand-computed ones.
#include <catch2/catch.hpp>

#include "shadecast/base/error.h"
#include "options/render_options.h"

using namespace shadecast;

namespace {

// The scene's own settings the options are applied to: none of them the defaults, so an
// option that resets a setting it was not given shows.
RenderSettings scene_settings() {
  RenderSettings s;
  s.camera.width = 800;
  s.camera.height = 500;
  s.shading = ShadingMode::flat;
  s.kernel = KernelRequest::generic;
  s.polygons = PolygonMode::triangles;
  s.specular_model = SpecularModel::blinn;
  s.supersample = 2;
  return s;
}

RenderSettings with(const std::vector<std::pair<std::string, std::string>>& options) {
  RenderSettings s = scene_settings();
  SettingsOverrides o;
  for (const auto& [name, value] : options) set_render_option(o, name, value);
  return o.applied_to(s);
}

}  // namespace

TEST_CASE("render options by name: one size alone keeps the aspect ratio", "[render_options]") {
  const RenderSettings w = with({{"width", "101"}});
  CHECK(w.camera.width == 101);
  CHECK(w.camera.height == 63);  // 101 * 500 / 800 = 63.125
  const RenderSettings h = with({{"height", "75"}});
  CHECK(h.camera.width == 120);  // 75 * 1.6
  CHECK(h.camera.height == 75);
  // Both sizes given, in either order: both are taken as given.
  for (const auto& both : {with({{"height", "10"}, {"width", "7"}}), with({{"width", "7"}, {"height", "10"}})}) {
    CHECK(both.camera.width == 7);
    CHECK(both.camera.height == 10);
  }
}

TEST_CASE("render options by name: each sets its setting", "[render_options]") {
  // Each value other than the scene's own, so an option that did nothing shows.
  const RenderSettings s = with({{"shading", "gouraud"}, {"specular", "phong"}, {"polygons", "lecture"},
                                 {"flat-point", "first_vertex"}, {"texture-filter", "bilinear"}, {"supersample", "3"},
                                 {"threads", "2"},
                                 {"aov", "z,terms,lights,face"}, {"kernel", "auto"}});
  CHECK(s.shading == ShadingMode::gouraud);
  CHECK(s.specular_model == SpecularModel::phong);
  CHECK(s.polygons == PolygonMode::lecture);
  CHECK(s.flat_point == FlatPoint::first_vertex);
  CHECK(s.texture_filter == TextureFilter::bilinear);
  CHECK(s.aovs.face);
  CHECK(s.supersample == 3);
  CHECK(s.threads == 2);
  CHECK((s.aovs.z && s.aovs.ambient && s.aovs.diffuse && s.aovs.specular && s.aovs.lights));
  CHECK_FALSE((s.aovs.n || s.aovs.p || s.aovs.id));
  CHECK(s.kernel == KernelRequest::automatic);
  // Nothing given: the scene's own settings, none of them the defaults.
  const RenderSettings none = with({});
  const RenderSettings own = scene_settings();
  CHECK(none.shading == own.shading);
  CHECK(none.camera.width == own.camera.width);
  CHECK(none.camera.height == own.camera.height);
  CHECK(none.kernel == own.kernel);
  CHECK(none.polygons == own.polygons);
  CHECK(none.specular_model == own.specular_model);
  CHECK(none.supersample == own.supersample);
  CHECK(none.texture_filter == own.texture_filter);
  CHECK(render_option_names() == std::vector<std::string>{"shading", "specular", "polygons", "flat-point",
                                                          "texture-filter", "width", "height", "supersample",
                                                          "threads", "aov", "kernel"});
}

TEST_CASE("render options by name: the command line's checks and messages", "[render_options]") {
  // The one integer parser the command line's checks use too (render_options.h).
  CHECK_THROWS_WITH(with({{"width", "0"}}), "--width 0: must be an integer in [1, 65536]");
  CHECK_THROWS_WITH(with({{"supersample", "65"}}), "--supersample 65: must be an integer in [1, 64]");
  CHECK_THROWS_WITH(with({{"threads", "2x"}}), "--threads 2x: not an integer (decimal digits expected)");
  CHECK_THROWS_WITH(with({{"width", "0x10"}}), "--width 0x10: not an integer (decimal digits expected)");
  CHECK_THROWS_WITH(with({{"polygons", "quads"}}), "--polygons: unknown mode \"quads\" (expected lecture or triangles)");
  CHECK_THROWS_WITH(with({{"shading", "gourad"}}),
                    "--shading: unknown mode \"gourad\" (expected none, flat, gouraud or phong); did you mean \"gouraud\"?");
  CHECK_THROWS_WITH(with({{"aov", "z,q"}}), Catch::StartsWith("--aov: unknown channel \"q\""));
  CHECK_THROWS_WITH(with({{"colour", "red"}}), Catch::Contains("unknown render option"));
  CHECK_THROWS_AS(with({{"kernel", "fast"}}), InputError);
  CHECK_THROWS_WITH(with({{"kernel", "fast"}}), Catch::Contains("--kernel") && Catch::Contains("fast") &&
                                                    Catch::Contains("auto") && Catch::Contains("generic"));
}

TEST_CASE("validate's mode list", "[render_options]") {
  const ValidateModes all = parse_validate_modes("");
  CHECK(all.modes.size() == 4);
  CHECK(all.fixed_function);
  const ValidateModes some = parse_validate_modes("phong,fixed");
  CHECK(some.modes == std::vector<ShadingMode>{ShadingMode::phong});
  CHECK(some.fixed_function);
  CHECK_FALSE(parse_validate_modes("flat").fixed_function);
  CHECK_THROWS_AS(parse_validate_modes("phongg"), InputError);
}
