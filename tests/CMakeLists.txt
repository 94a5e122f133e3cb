find_package(Catch2 2 REQUIRED)
include(Catch)

add_executable(shadecast_tests
  main.cpp
  obj_oracle.cpp
  reference.cpp
  stability_cases.cpp
  test_atomic_file.cpp
  test_camera.cpp
  test_foreign_inputs.cpp
  test_hostile_input.cpp
  test_cli.cpp
  test_interpolation.cpp
  test_kernels.cpp
  test_layers.cpp
  test_lighting.cpp
  test_mesh_generator.cpp
  test_numerics.cpp
  test_obj_differential.cpp
  test_obj_reader.cpp
  test_mesh_loader.cpp
  test_normals.cpp
  test_render.cpp
  test_robustness.cpp
  test_scene_loader.cpp
  test_scenes.cpp
  test_sheet.cpp
  test_transform.cpp
)
# tinyobjloader is the oracle of the differential test (obj_oracle.cpp), not a dependency of the core.
target_link_libraries(shadecast_tests PRIVATE shadecast_images Catch2::Catch2 tinyobjloader::tinyobjloader_double)
if(SHADECAST_HAVE_GL)
  target_sources(shadecast_tests PRIVATE test_validate.cpp test_validate_image.cpp)
  target_link_libraries(shadecast_tests PRIVATE shadecast_raster)
else()
  message(STATUS "tests/test_validate.cpp skipped: no OpenGL")
endif()
target_compile_definitions(shadecast_tests PRIVATE
  SHADECAST_BIN="$<TARGET_FILE:shadecast>"
  SHADECAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SHADECAST_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_dependencies(shadecast_tests shadecast)
# A hang fails the test instead of stalling CI.
set(_test_env "")
if(SHADECAST_SANITIZE)
  set(_test_env "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endif()
catch_discover_tests(shadecast_tests PROPERTIES TIMEOUT 300 ENVIRONMENT "${_test_env}")

# The stability table of docs/numerics.md (not a test: it prints; the bounds are
# asserted by test_numerics.cpp).
add_executable(stability_report stability_report.cpp stability_cases.cpp reference.cpp)
target_link_libraries(stability_report PRIVATE shadecast_core)
