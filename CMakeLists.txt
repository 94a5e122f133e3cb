# SPDX-License-Identifier: Apache-2.0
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
# SHA-256 of the inputs an image records (base/content_hash.h): GNU Nettle, found through
# its pkg-config file (it ships no CMake package).
find_package(PkgConfig REQUIRED)
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)
# The core writes EXR (OpenEXR's own library) and the PNG preview (libpng) itself;
# OpenImageIO is only the image plugin's (src/image_plugin/).
find_package(OpenEXR 3 REQUIRED)
find_package(PNG REQUIRED)

if(CMAKE_LIBRARY_ARCHITECTURE AND (NOT DEFINED CACHE{CMAKE_INSTALL_LIBDIR} OR "$CACHE{CMAKE_INSTALL_LIBDIR}" STREQUAL "lib"))
  set(CMAKE_INSTALL_LIBDIR "lib/${CMAKE_LIBRARY_ARCHITECTURE}" CACHE PATH "Object code libraries (lib/<multiarch>)" FORCE)
endif()
include(GNUInstallDirs)
set(SHADECAST_PLUGIN_LIBDIR "${CMAKE_INSTALL_FULL_LIBDIR}/shadecast")
# The plugins' folder from the program's and from the library's, so that an installed
# prefix finds its own plugins wherever it was moved (base/plugin_loader.cpp).
file(RELATIVE_PATH SHADECAST_PLUGIN_FROM_BINDIR "${CMAKE_INSTALL_FULL_BINDIR}" "${SHADECAST_PLUGIN_LIBDIR}")
file(RELATIVE_PATH SHADECAST_PLUGIN_FROM_LIBDIR "${CMAKE_INSTALL_FULL_LIBDIR}" "${SHADECAST_PLUGIN_LIBDIR}")

# One folder of src/, one target: each stage is a static library that links only the
# stages below it (docs/architecture.md), each plugin a static library of its folder
# plus the MODULE that exports its one entry point. The internal headers sit beside
# their .cpp files (included as "stage/unit.h" from src/); include/shadecast/ holds
# only what is installed (cmake/library.cmake).
include(cmake/plugins.cmake)
pkg_check_modules(EPOXY IMPORTED_TARGET epoxy)
set(SHADECAST_HAVE_GL ${EPOXY_FOUND})
if(NOT SHADECAST_HAVE_GL)
  message(STATUS "libepoxy (OpenGL/EGL) not found: the rasterizer validation is skipped "
                 "(scripts/install-deps.sh installs libepoxy-dev, libegl-dev, libgl-dev and Mesa)")
endif()
set(_folders base scene shade trace io validate options job image_plugin textures)
if(SHADECAST_HAVE_GL)
  list(APPEND _folders validate/gl)
endif()
foreach(folder IN LISTS _folders)
  add_subdirectory(src/${folder})
endforeach()
# The core: the stages, for the front ends (cli/, api/, the tests, bench/, fuzz/).
add_library(shadecast_core INTERFACE)
target_link_libraries(shadecast_core INTERFACE shadecast_validate shadecast_job)
add_subdirectory(src/cli)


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

