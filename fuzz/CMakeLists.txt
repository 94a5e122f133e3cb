# libFuzzer targets for the OBJ and scene loaders (clang only; scripts/fuzz.sh).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SHADECAST_FUZZ needs clang: cmake -DCMAKE_CXX_COMPILER=clang++ -DSHADECAST_FUZZ=ON")
endif()
foreach(target fuzz_obj fuzz_scene)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE shadecast_core)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
