# SPDX-License-Identifier: Apache-2.0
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
  test_heat_map.cpp
  test_huge_pages.cpp
  test_hostile_input.cpp
  test_camera_header.cpp
  test_ignored_inputs.cpp
  test_image_seam.cpp
  test_hostile_outputs.cpp
  test_cli.cpp
  test_farm.cpp
  test_interpolation.cpp
  test_job.cpp
  test_kernels.cpp
  test_layers.cpp
  test_lighting.cpp
  test_mesh_generator.cpp
  test_numerics.cpp
  test_obj_differential.cpp
  test_obj_reader.cpp
  test_obj_scene.cpp
  test_mesh_loader.cpp
  test_normals.cpp
  test_polygons.cpp
  test_render.cpp
  test_robustness.cpp
  test_same_bits.cpp
  test_scene_loader.cpp
  test_scene_overrides.cpp
  test_scenes.cpp
  test_sheet.cpp
  test_smoothing.cpp
  test_textures.cpp
  test_transform.cpp
  test_value_tables.cpp
)
# tinyobjloader is the oracle of the differential test (obj_oracle.cpp), not a dependency of the core.
target_link_libraries(shadecast_tests PRIVATE shadecast_core shadecast_images shadecast_textures Catch2::Catch2 tinyobjloader::tinyobjloader_double)
# OpenEXR's own file writer is the reference of the EXR writer's bytes (test_image_seam.cpp).
target_link_libraries(shadecast_tests PRIVATE OpenEXR::OpenEXR)
# The schema is read as JSON (test_value_tables.cpp).
target_link_libraries(shadecast_tests PRIVATE nlohmann_json::nlohmann_json)
if(SHADECAST_HAVE_GL)
  target_sources(shadecast_tests PRIVATE test_validate.cpp test_validate_image.cpp test_validate_models.cpp)
  target_link_libraries(shadecast_tests PRIVATE shadecast_validate_gl)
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
  # intercept_tls_get_addr=0: GCC 12's sanitizer runtime takes a dynamic TLS block of a
  # dlopen'ed library (the plugins' OpenImageIO) for a glibc 2.19 header by chance and its
  # leak tracer dies reading it ("Tracer caught signal 11", google/sanitizers#1322; fixed
  # after GCC 13). Off, LeakSanitizer does not scan those blocks (lsan.supp says what that
  # hides); print_suppressions=0 keeps its statistics out of the one-line error checks.
  set(_test_env "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0:intercept_tls_get_addr=0")
endif()
catch_discover_tests(shadecast_tests PROPERTIES TIMEOUT 300 ENVIRONMENT "${_test_env}")

# The stability table of docs/numerics.md (not a test: it prints; the bounds are
# asserted by test_numerics.cpp).
add_executable(stability_report stability_report.cpp stability_cases.cpp reference.cpp)
target_link_libraries(stability_report PRIVATE shadecast_core)

# The real engines (tests/farm/): a one-node Slurm cluster (as root) and GNU parallel
# render bands and frame ranges; exit 77 (skipped) where they cannot run, a failure
# under CI=true. They share the machine's cores, so they do not run together.
add_executable(exr_same_bits farm/exr_same_bits.cpp)
target_link_libraries(exr_same_bits PRIVATE OpenImageIO::OpenImageIO)
foreach(_engine slurm parallel)
  add_test(NAME farm_${_engine}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/farm/${_engine}.sh $<TARGET_FILE:shadecast> $<TARGET_FILE:exr_same_bits>)
  set_tests_properties(farm_${_engine} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RESOURCE_LOCK farm)
endforeach()
# The library, its installed package and the Python module (issue 15; docs/api.md,
# docs/python.md): the render options by name, then Python drivers, run with Debian's
# python3 (cmake/library.cmake).
target_sources(shadecast_tests PRIVATE test_render_options.cpp)
if(SHADECAST_HAVE_PYTHON AND SHADECAST_SANITIZE)
  # python3, the installed consumer and the .deb would each need the ASan runtime
  # preloaded (and the .deb would depend on libasan): they run in the plain build.
  message(STATUS "install_consumer, python_module, python_docs, python_types, docs, debian_package: not under SHADECAST_SANITIZE")
elseif(SHADECAST_HAVE_PYTHON)
  add_test(NAME install_consumer
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_install.py ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install_consumer PROPERTIES TIMEOUT 300 ENVIRONMENT "CMAKE_COMMAND=${CMAKE_COMMAND}")
  add_test(NAME python_module
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_python.py $<TARGET_FILE:shadecast> ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_module PROPERTIES TIMEOUT 300 ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  # Keywords from the options table, TypeError and FileNotFoundError, Scene.camera and
  # .lights without a reload, to_srgb (issue 32 item 7, issue 33 families 4 and 10).
  add_test(NAME python_idioms
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_python_idioms.py $<TARGET_FILE:shadecast> ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_idioms PROPERTIES TIMEOUT 300 ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  # Every runnable block of README.md and docs/*.md (issue 24), and the same test
  # shown to fail on a page broken on purpose.
  add_test(NAME docs COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_docs.py ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs PROPERTIES TIMEOUT 900 RESOURCE_LOCK "farm;cpack")
  # The same pages on another kind of CPU: Embree and the kernels pinned one ISA below
  # this one's (issue 30: the digits a page shows are the same everywhere).
  add_test(NAME docs_pinned COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_docs.py ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs_pinned PROPERTIES TIMEOUT 900 RESOURCE_LOCK "farm;cpack" ENVIRONMENT "SHADECAST_DOCS_PIN=below-native")
  # The folders, targets, installed headers and include directions docs/architecture.md draws.
  add_test(NAME layout COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_layout.py ${PROJECT_SOURCE_DIR})
  # LICENSE, the SPDX identifier of every source file, the package's copyright (issue 32).
  add_test(NAME licence COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_licence.py ${PROJECT_SOURCE_DIR})
  add_test(NAME docs_drift
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_docs_drift.py ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs_drift PROPERTIES TIMEOUT 300)
  add_test(NAME python_types
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_python_types.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_types PROPERTIES TIMEOUT 300 ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  add_test(NAME python_docs COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_python_docs.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_docs PROPERTIES TIMEOUT 300 ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MPLBACKEND=Agg")
  find_program(DPKG_DEB dpkg-deb)
  if(DPKG_DEB)
    add_test(NAME debian_package
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_deb.py ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
    set_tests_properties(debian_package PROPERTIES TIMEOUT 300 RESOURCE_LOCK cpack ENVIRONMENT "CPACK_COMMAND=${CMAKE_CPACK_COMMAND}")
  endif()
endif()
if(Python3_Interpreter_FOUND)
  add_test(NAME cli_machine_output
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_json.py $<TARGET_FILE:shadecast> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_machine_output PROPERTIES TIMEOUT 300)
  add_test(NAME cli_habits
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_habits.py $<TARGET_FILE:shadecast> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_habits PROPERTIES TIMEOUT 300)
  add_test(NAME scene_schema
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_schema.py $<TARGET_FILE:shadecast> ${PROJECT_SOURCE_DIR})
  set_tests_properties(scene_schema PROPERTIES TIMEOUT 300)
endif()
