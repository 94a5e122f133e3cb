# Benchmarks (scripts/bench.sh runs them in full; ctest runs them with --smoke, which
# checks the harness and never fails on speed).
foreach(b error_vs_time throughput)
  add_executable(${b} ${b}.cpp)
  target_link_libraries(${b} PRIVATE shadecast_images CLI11::CLI11)
  target_compile_definitions(${b} PRIVATE SHADECAST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
add_executable(parse_only parse_only.cpp)
target_link_libraries(parse_only PRIVATE tinyobjloader::tinyobjloader_double)
add_executable(targets targets.cpp)
target_link_libraries(targets PRIVATE shadecast_images CLI11::CLI11)
target_compile_definitions(targets PRIVATE SHADECAST_EXE="$<TARGET_FILE:shadecast>"
                                           SHADECAST_PARSE_ONLY="$<TARGET_FILE:parse_only>")
add_dependencies(targets shadecast parse_only)
if(SHADECAST_BUILD_TESTS)
  add_test(NAME bench_smoke_targets
           COMMAND targets --smoke --out ${CMAKE_CURRENT_BINARY_DIR}/smoke_targets.md)
  add_test(NAME bench_smoke_error_vs_time
           COMMAND error_vs_time --smoke --csv ${CMAKE_CURRENT_BINARY_DIR}/smoke_error_vs_time.csv)
  add_test(NAME bench_smoke_throughput
           COMMAND throughput --smoke --out ${CMAKE_CURRENT_BINARY_DIR}/smoke_RESULTS.md)
endif()
