# base/: value types and the process's plumbing (files, memory, plugins), below every stage.
# SPDX-License-Identifier: Apache-2.0
shadecast_generated_header(plugin_paths "where the plugins are installed"
  "#define SHADECAST_PLUGIN_LIBDIR \"${SHADECAST_PLUGIN_LIBDIR}\"\n\
#define SHADECAST_PLUGIN_FROM_BINDIR \"${SHADECAST_PLUGIN_FROM_BINDIR}\"\n\
#define SHADECAST_PLUGIN_FROM_LIBDIR \"${SHADECAST_PLUGIN_FROM_LIBDIR}\"\n")
add_library(shadecast_base STATIC allocator.cpp arena_threads.cpp atomic_file.cpp content_hash.cpp cpu_target.cpp exr_header_check.cpp huge_pages.cpp image_budget.cpp input_file.cpp memory_stats.cpp muted_stderr.cpp
  plugin_loader.cpp)
# include/: the installed API; src/: every stage's internal headers ("scene/mesh.h").
target_include_directories(shadecast_base PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src
  PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(shadecast_base PUBLIC TBB::tbb fmt::fmt ${CMAKE_DL_LIBS} PRIVATE PkgConfig::NETTLE)
set_target_properties(shadecast_base PROPERTIES POSITION_INDEPENDENT_CODE ON)
