cmake_minimum_required(VERSION 3.25)
project(shadecast VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SHADECAST_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SHADECAST_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SHADECAST_FUZZ "Build the libFuzzer targets in fuzz/ (clang, with ASan and UBSan)" OFF)

add_compile_options(-Wall -Wextra)
# No fused multiply-add contraction: a vectorised (or AVX-512 cloned) shading kernel
# and the scalar generic one must round every operation alike to give the same bits
# (docs/kernels.md). GCC contracts a * b + c by default in GNU mode and on FMA targets.
# -fno-math-errno: nothing reads errno after a math call, and with it set GCC cannot
# vectorise sqrt (it must keep the scalar call that would set errno).
add_compile_options(-ffp-contract=off -fno-math-errno)
if(SHADECAST_FUZZ)
  # Every object (the readers and loaders, not just the harness) coverage-instrumented
  # for libFuzzer, which guides the mutations; the fuzz targets link the fuzzer's main
  # (fuzz/CMakeLists.txt). The sanitizers are SHADECAST_SANITIZE's, below.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(SHADECAST_SANITIZE OR SHADECAST_FUZZ)
  # -fno-sanitize-recover: a UB report aborts, so the suite fails and the fuzzer saves
  # the input as a crash instead of printing and going on.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # GCC 12 reports a false -Wmaybe-uninitialized inside <regex> (used by CLI11) only
  # when the code is instrumented; the plain build stays fully warning-free.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

# Every dependency is a Debian package, found by its own CMake config (scripts/install-deps.sh).
find_package(embree 3.13 REQUIRED)
find_package(OpenImageIO REQUIRED)
# Debian 12's OpenImageIO config names /usr/include/opencv4 among its include folders
# although libopenimageio-dev does not depend on OpenCV; CMake refuses a missing folder,
# so keep only the folders that exist rather than pull in OpenCV's headers.
get_target_property(_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
set(_oiio_existing)
foreach(_dir IN LISTS _oiio_includes)
  if(EXISTS "${_dir}")
    list(APPEND _oiio_existing "${_dir}")
  endif()
endforeach()
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_existing}")
find_package(tinyobjloader REQUIRED)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(FastFloat REQUIRED)
# SHA-256 of the inputs an image records (base/content_hash.h).
find_package(OpenSSL REQUIRED)
# The core writes EXR (OpenEXR's own library) and the PNG preview (libpng) itself;
# OpenImageIO is only the image plugin's (src/image_plugin/).
find_package(OpenEXR 3 REQUIRED)
find_package(PNG REQUIRED)

add_library(shadecast_core STATIC
  src/base/allocator.cpp
  src/base/atomic_file.cpp
  src/base/content_hash.cpp
  src/base/input_file.cpp
  src/base/memory_stats.cpp
  src/base/plugin_loader.cpp
  src/scene/aovs.cpp
  src/scene/lights.cpp
  src/scene/mesh_generator.cpp
  src/scene/mesh_loader.cpp
  src/scene/mtl_reader.cpp
  src/scene/obj_reader.cpp
  src/scene/normals.cpp
  src/scene/polygons.cpp
  src/scene/render_options.cpp
  src/scene/render_settings.cpp
  src/scene/scene.cpp
  src/scene/scene_info.cpp
  src/scene/scene_loader.cpp
  src/scene/transform.cpp
  src/shade/features.cpp
  src/shade/interpolation.cpp
  src/shade/scanline.cpp
  src/shade/prepass.cpp
  src/shade/shading_kernel.cpp
  src/trace/accel.cpp
  src/trace/camera.cpp
  src/trace/framebuffer.cpp
  src/trace/render.cpp
  src/trace/surface.cpp
  src/io/band_assembly.cpp
  src/io/exr_file.cpp
  src/io/frame_image.cpp
  src/io/image_files.cpp
  src/io/image_formats.cpp
  src/io/image_plugin.cpp
  src/io/png_file.cpp
  src/io/provenance.cpp
  src/validate/image_check.cpp
  src/validate/sheet.cpp
  src/textures/texture_loader.cpp
)
target_include_directories(shadecast_core PUBLIC include PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# The image plugin's ABI (io/image_plugin.h): a hash of every header whose types cross
# the executable-plugin boundary, with the version. CMake re-runs when one changes, so
# an executable and a plugin agree exactly when they come from the same sources.
# The libraries go to Debian's multiarch folder (lib/x86_64-linux-gnu) under every
# prefix: GNUInstallDirs picks it for /usr alone, at configure time, while cpack puts
# the configure-time layout under /usr (the .deb). "lib", the old default, is replaced.
if(CMAKE_LIBRARY_ARCHITECTURE AND (NOT DEFINED CACHE{CMAKE_INSTALL_LIBDIR} OR "$CACHE{CMAKE_INSTALL_LIBDIR}" STREQUAL "lib"))
  set(CMAKE_INSTALL_LIBDIR "lib/${CMAKE_LIBRARY_ARCHITECTURE}" CACHE PATH "Object code libraries (lib/<multiarch>)" FORCE)
endif()
include(GNUInstallDirs)
set(_abi_headers
  include/shadecast/io/image_plugin.h include/shadecast/io/image.h include/shadecast/io/image_file.h
  include/shadecast/io/sheet_image.h include/shadecast/scene/aovs.h)
set(_abi "${PROJECT_VERSION}")
foreach(_h IN LISTS _abi_headers)
  file(SHA256 "${PROJECT_SOURCE_DIR}/${_h}" _hash)
  string(APPEND _abi ":${_hash}")
endforeach()
string(SHA256 SHADECAST_IMAGE_PLUGIN_ABI "${_abi}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_abi_headers})
# Where an installed executable finds the plugin (bin/ -> lib/<arch>/shadecast/).
set(SHADECAST_PLUGIN_LIBDIR "${CMAKE_INSTALL_FULL_LIBDIR}/shadecast")
file(RELATIVE_PATH SHADECAST_PLUGIN_RELDIR "${CMAKE_INSTALL_FULL_BINDIR}" "${SHADECAST_PLUGIN_LIBDIR}")
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/generated/image_plugin_abi.h.new"
  "// Generated by CMakeLists.txt: the image plugin's ABI and where it is installed.\n"
  "#pragma once\n"
  "#define SHADECAST_IMAGE_PLUGIN_ABI \"${SHADECAST_IMAGE_PLUGIN_ABI}\"\n"
  "#define SHADECAST_PLUGIN_LIBDIR \"${SHADECAST_PLUGIN_LIBDIR}\"\n"
  "#define SHADECAST_PLUGIN_RELDIR \"${SHADECAST_PLUGIN_RELDIR}\"\n")
file(COPY_FILE "${CMAKE_CURRENT_BINARY_DIR}/generated/image_plugin_abi.h.new"
     "${CMAKE_CURRENT_BINARY_DIR}/generated/image_plugin_abi.h" ONLY_IF_DIFFERENT)
target_link_libraries(shadecast_core
  PUBLIC TBB::tbb fmt::fmt ${CMAKE_DL_LIBS}
  PRIVATE embree FastFloat::fast_float nlohmann_json::nlohmann_json OpenSSL::Crypto OpenEXR::OpenEXR PNG::PNG)
# Position-independent: the image plugin links the core too.
set_target_properties(shadecast_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The image plugin (src/image_plugin/, io/image_plugin.h): what only OpenImageIO does
# here (JPEG, sheets, heat maps, reading PNG/JPEG/TIFF). Linked directly by the tests
# and benchmarks, and built into libshadecast-images.so, which the core loads only for
# a command that needs it. Its headers are private to its folder.
add_library(shadecast_images STATIC src/image_plugin/foreign_reader.cpp src/image_plugin/heat_map.cpp
  src/image_plugin/image_functions.cpp
  src/image_plugin/oiio_writer.cpp src/image_plugin/sheet_writer.cpp)
target_include_directories(shadecast_images PUBLIC src/image_plugin)
target_link_libraries(shadecast_images PUBLIC shadecast_core OpenImageIO::OpenImageIO)
set_target_properties(shadecast_images PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(shadecast_image_plugin MODULE src/image_plugin/entry.cpp)
target_link_libraries(shadecast_image_plugin PRIVATE shadecast_images)
# Only the entry point is exported; the plugin's copy of the core stays private to it.
target_link_options(shadecast_image_plugin PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(shadecast_image_plugin PROPERTIES OUTPUT_NAME shadecast-images PREFIX lib
  CXX_VISIBILITY_PRESET hidden LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The texture system (textures/texture_plugin.h): OpenImageIO's TextureSystem behind
# shade/texture_sampler.h, in libshadecast-textures.so, which the core dlopens only for
# a scene with texture maps; the tests link shadecast_textures directly. Its ABI string
# hashes the headers whose types cross that boundary.
set(_texture_abi_headers
  include/shadecast/textures/texture_plugin.h include/shadecast/shade/texture_sampler.h
  include/shadecast/scene/material.h include/shadecast/scene/mesh.h include/shadecast/base/vec3.h)
set(_texture_abi "${PROJECT_VERSION}")
foreach(_h IN LISTS _texture_abi_headers)
  file(SHA256 "${PROJECT_SOURCE_DIR}/${_h}" _hash)
  string(APPEND _texture_abi ":${_hash}")
endforeach()
string(SHA256 SHADECAST_TEXTURE_PLUGIN_ABI "${_texture_abi}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_texture_abi_headers})
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/generated/texture_plugin_abi.h.new"
  "// Generated by CMakeLists.txt: the texture plugin's ABI.\n"
  "#pragma once\n"
  "#define SHADECAST_TEXTURE_PLUGIN_ABI \"${SHADECAST_TEXTURE_PLUGIN_ABI}\"\n")
file(COPY_FILE "${CMAKE_CURRENT_BINARY_DIR}/generated/texture_plugin_abi.h.new"
     "${CMAKE_CURRENT_BINARY_DIR}/generated/texture_plugin_abi.h" ONLY_IF_DIFFERENT)
add_library(shadecast_textures STATIC src/textures/oiio_textures.cpp)
target_link_libraries(shadecast_textures PUBLIC shadecast_core OpenImageIO::OpenImageIO)
set_target_properties(shadecast_textures PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(shadecast_texture_plugin MODULE src/textures/texture_plugin_entry.cpp)
target_link_libraries(shadecast_texture_plugin PRIVATE shadecast_textures)
target_link_options(shadecast_texture_plugin PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(shadecast_texture_plugin PROPERTIES OUTPUT_NAME shadecast-textures PREFIX lib
  CXX_VISIBILITY_PRESET hidden LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS shadecast_texture_plugin LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/shadecast)

# The rasterizer validation (raster.h, validate.h): OpenGL 4.5 through EGL and libepoxy.
# Without them the rest builds and `shadecast validate` says it is unavailable.
find_package(PkgConfig)
if(PkgConfig_FOUND)
  pkg_check_modules(EPOXY IMPORTED_TARGET epoxy)
endif()
if(EPOXY_FOUND)
  add_library(shadecast_raster STATIC src/validate/lighting_glsl.cpp src/validate/raster.cpp src/validate/validate.cpp)
  target_link_libraries(shadecast_raster PUBLIC shadecast_core PRIVATE PkgConfig::EPOXY nlohmann_json::nlohmann_json)
  set(SHADECAST_HAVE_GL ON)
else()
  message(STATUS "libepoxy (OpenGL/EGL) not found: the rasterizer validation is skipped "
                 "(scripts/install-deps.sh installs libepoxy-dev, libegl-dev, libgl-dev and Mesa)")
  set(SHADECAST_HAVE_GL OFF)
endif()

add_executable(shadecast src/cli/main.cpp src/cli/options.cpp src/cli/commands.cpp src/cli/progress.cpp)
target_link_libraries(shadecast PRIVATE shadecast_core CLI11::CLI11)
# info --json, render --stats-json (issue 15).
target_sources(shadecast PRIVATE src/cli/machine_output.cpp)
target_link_libraries(shadecast PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(shadecast PRIVATE SHADECAST_VERSION="${PROJECT_VERSION}")
add_dependencies(shadecast shadecast_image_plugin shadecast_texture_plugin)
if(SHADECAST_HAVE_GL)
  target_link_libraries(shadecast PRIVATE shadecast_raster)
  target_compile_definitions(shadecast PRIVATE SHADECAST_HAVE_GL=1)
endif()
set_target_properties(shadecast PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The executable and its plugin (io/image_plugin.h finds it there from bin/).
install(TARGETS shadecast RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS shadecast_image_plugin LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/shadecast)

# The library, its headers, the CMake package, the Python module and the .deb
# (cmake/library.cmake; docs/api.md, docs/python.md).
include(cmake/library.cmake)

if(SHADECAST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(bench)
if(SHADECAST_FUZZ)
  add_subdirectory(fuzz)
endif()

# The batch kernels vectorise only where GCC may compute both sides of a select
# (if-conversion); -fno-trapping-math allows it. It changes no result: nothing here
# enables floating-point traps or reads the exception flags.
set_source_files_properties(src/shade/shading_kernel.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
