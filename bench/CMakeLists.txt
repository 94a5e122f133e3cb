# SPDX-License-Identifier: Apache-2.0
# Benchmarks (scripts/bench.sh runs them in full; ctest runs them with --smoke, which
# checks the harness and never fails on speed).
foreach(b error_vs_time throughput)
  add_executable(${b} ${b}.cpp)
  target_link_libraries(${b} PRIVATE shadecast_images CLI11::CLI11)
  target_compile_definitions(${b} PRIVATE SHADECAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# Textured Phong against untextured and the floor (issue 23).
add_executable(textured textured.cpp)
target_link_libraries(textured PRIVATE shadecast_images shadecast_textures CLI11::CLI11)
# One texture lookup's cost: scalar, with the thread's Perthread, batched (issue 23).
add_executable(texture_lookups texture_lookups.cpp)
target_link_libraries(texture_lookups PRIVATE shadecast_images shadecast_textures CLI11::CLI11)
add_executable(parse_only parse_only.cpp)
target_link_libraries(parse_only PRIVATE tinyobjloader::tinyobjloader_double)
# The EXR write against one checked write of its bytes, before and after issue 34.
add_executable(writes writes.cpp)
target_link_libraries(writes PRIVATE shadecast_images CLI11::CLI11 OpenEXR::OpenEXR)
if(SHADECAST_BUILD_TESTS)
  add_test(NAME bench_smoke_writes COMMAND writes --smoke --out ${CMAKE_CURRENT_BINARY_DIR}/smoke_writes.md)
endif()
add_executable(targets targets.cpp)
target_link_libraries(targets PRIVATE shadecast_images CLI11::CLI11 embree)  # embree: --bvh, Embree's own build
target_compile_definitions(targets PRIVATE SHADECAST_EXE="$<TARGET_FILE:shadecast>"
                                           SHADECAST_PARSE_ONLY="$<TARGET_FILE:parse_only>")
add_dependencies(targets shadecast parse_only)
if(SHADECAST_BUILD_TESTS)
  add_test(NAME bench_smoke_targets
           COMMAND targets --smoke --out ${CMAKE_CURRENT_BINARY_DIR}/smoke_targets.md)
  add_test(NAME bench_smoke_error_vs_time
           COMMAND error_vs_time --smoke --csv ${CMAKE_CURRENT_BINARY_DIR}/smoke_error_vs_time.csv)
  add_test(NAME bench_smoke_textured COMMAND textured --smoke --out ${CMAKE_CURRENT_BINARY_DIR}/smoke_textured.md)
  add_test(NAME bench_smoke_texture_lookups
           COMMAND texture_lookups --smoke --out ${CMAKE_CURRENT_BINARY_DIR}/smoke_texture_lookups.md)
  add_test(NAME bench_smoke_throughput
           COMMAND throughput --smoke --out ${CMAKE_CURRENT_BINARY_DIR}/smoke_RESULTS.md)
endif()

# Time to image from an OBJ (issue 12): bench/load against tinyobjloader (parse_only)
# and llvmpipe doing the same job (gl_job: tinyobjloader through the tests' oracle, the
# validation's OpenGL rasterizer).
add_executable(peak_rss peak_rss.cpp)
add_executable(load load.cpp)
target_link_libraries(load PRIVATE shadecast_images CLI11::CLI11)
if(SHADECAST_HAVE_GL)
  add_executable(gl_job gl_job.cpp ${PROJECT_SOURCE_DIR}/tests/obj_oracle.cpp)
  target_include_directories(gl_job PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(gl_job PRIVATE shadecast_images shadecast_validate_gl tinyobjloader::tinyobjloader_double)
  set(_gl_job "$<TARGET_FILE:gl_job>")
  add_dependencies(load gl_job)
else()
  set(_gl_job "")
endif()
target_compile_definitions(load PRIVATE SHADECAST_EXE="$<TARGET_FILE:shadecast>"
                                        SHADECAST_PARSE_ONLY="$<TARGET_FILE:parse_only>"
                                        SHADECAST_GL_JOB="${_gl_job}"
                                        SHADECAST_PEAK_RSS="$<TARGET_FILE:peak_rss>")
add_dependencies(load shadecast parse_only peak_rss)
if(SHADECAST_BUILD_TESTS)
  add_test(NAME bench_smoke_load COMMAND load --smoke --out ${CMAKE_CURRENT_BINARY_DIR}/smoke_load.md)
endif()
