# SPDX-License-Identifier: Apache-2.0
# libshadecast.so (shadecast.h, docs/api.md), its headers and CMake package, the Python
# module (docs/python.md) and the Debian package. Included by the top CMakeLists.txt.
#
# The library is shared, with the core linked into it and hidden behind a version
# script: a program that links shadecast::shadecast needs none of Embree's, oneTBB's
# or fmt's development files (the package's config finds no dependency), only their
# runtime libraries, and the one exported surface is the API
# (src/api/libshadecast.map). Like the command line, it writes and reads images
# through the image plugin, loaded (from beside it, or its shadecast/ folder) on the
# first call that needs it, so rendering alone never loads OpenImageIO.
include(CMakePackageConfigHelpers)

add_subdirectory(src/api)

# shadecast.h and every header it includes (the consumer test builds against the
# installed ones alone, so a header missing here fails it).
set(SHADECAST_PUBLIC_HEADERS
  shadecast.h base/error.h base/index.h base/named_values.h base/vec3.h scene/aovs.h scene/render_settings.h io/image.h
  trace/framebuffer.h validate/bounds.h)
foreach(_h IN LISTS SHADECAST_PUBLIC_HEADERS)
  get_filename_component(_dir "${_h}" DIRECTORY)
  install(FILES include/shadecast/${_h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/shadecast/${_dir} COMPONENT dev)
endforeach()

install(TARGETS shadecast_library EXPORT shadecastTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(SHADECAST_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/shadecast)
install(EXPORT shadecastTargets NAMESPACE shadecast:: DESTINATION ${SHADECAST_CMAKE_DIR})
configure_package_config_file(cmake/shadecastConfig.cmake.in ${CMAKE_BINARY_DIR}/shadecastConfig.cmake
  INSTALL_DESTINATION ${SHADECAST_CMAKE_DIR})
# 0.x: a minor version may change the API.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/shadecastConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/shadecastConfig.cmake ${CMAKE_BINARY_DIR}/shadecastConfigVersion.cmake
  DESTINATION ${SHADECAST_CMAKE_DIR})

# The Python module: python/shadecast/__init__.py over the binding _shadecast
# (src/python/module.cpp), laid out as a package in build/python (PYTHONPATH for the
# tests) and installed into the prefix's lib/python3.X/dist-packages: Debian's python3
# reads it under /usr/local (cmake --install's default prefix) and /usr (the .deb);
# another prefix is put on PYTHONPATH.
# Debian's python3: python3-numpy, -openimageio and -jsonschema are installed for it (a
# pyenv or venv python3 ahead on PATH has none of them).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG QUIET)
if(pybind11_FOUND AND Python3_FOUND)
  set(SHADECAST_PYTHON_INSTALL_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages
      CACHE STRING "Where cmake --install puts the Python module, relative to the prefix")
  add_subdirectory(src/python)
  set(SHADECAST_HAVE_PYTHON ON)
else()
  message(STATUS "pybind11 or Python 3 not found: the Python module is skipped "
                 "(scripts/install-deps.sh installs pybind11-dev, python3-dev and python3-numpy)")
  set(SHADECAST_HAVE_PYTHON OFF)
endif()

# `cpack -G DEB` in the build folder: one package with the command line, its plugin,
# the library, headers, CMake package and Python module, installed under /usr
# (docs/api.md, "The Debian package"). Its dependencies are Debian 12's runtime
# packages of every library the binaries need (tests/test_deb.py checks each), EGL and
# Mesa for `validate`, the font of the sheets, and python3 with numpy for the module.
# What Debian's lintian asks of a package (tests/test_deb.py runs it; docs/api.md lists
# the warnings left): the copyright and changelog in /usr/share/doc/shadecast, a man
# page made from --help at build time (Debian's help2man), stripped binaries.
install(FILES packaging/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})
# What the man page points to (issue 32): the user pages in the doc folder, and the
# example scenes and the scene schema in the data folder (share/shadecast), where a user
# of the package renders `scenes/showcase.json` as the README does.
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs FILES_MATCHING PATTERN "*.md" PATTERN "*.png")
install(DIRECTORY scenes DESTINATION ${CMAKE_INSTALL_DATADIR}/shadecast)
install(FILES docs/scene.schema.json DESTINATION ${CMAKE_INSTALL_DATADIR}/shadecast)
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/changelog.gz
  COMMAND gzip -9n < ${PROJECT_SOURCE_DIR}/packaging/changelog > ${CMAKE_BINARY_DIR}/changelog.gz
  DEPENDS packaging/changelog VERBATIM)
add_custom_target(package_changelog ALL DEPENDS ${CMAKE_BINARY_DIR}/changelog.gz)
install(FILES ${CMAKE_BINARY_DIR}/changelog.gz DESTINATION ${CMAKE_INSTALL_DOCDIR})
find_program(HELP2MAN help2man)
if(HELP2MAN)
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/shadecast.1.gz
    COMMAND ${PROJECT_SOURCE_DIR}/packaging/make-man.sh $<TARGET_FILE:shadecast> ${CMAKE_BINARY_DIR}/shadecast.1.gz
    DEPENDS shadecast packaging/make-man.sh VERBATIM)
  add_custom_target(man_page ALL DEPENDS ${CMAKE_BINARY_DIR}/shadecast.1.gz)
  install(FILES ${CMAKE_BINARY_DIR}/shadecast.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "help2man not found: no man page (scripts/install-deps.sh installs it)")
endif()
set(CPACK_STRIP_FILES ON)

set(CPACK_PACKAGE_NAME shadecast)
set(CPACK_PACKAGE_VENDOR "shadecast")
set(CPACK_PACKAGE_CONTACT "shadecast maintainers <maintainers@users.noreply.shadecast.example>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Ray-cast shader of the classic illumination model (library, CLI, Python module)")
set(CPACK_PACKAGE_DESCRIPTION "shadecast renders the classic illumination model (ambient, Lambert
diffuse, Phong or Blinn specular; point, directional and spot lights with
attenuation) under none, flat, Gouraud and Phong shading with a ray caster
(Embree, oneTBB), writes linear OpenEXR with AOVs and per-light layers, and
validates against OpenGL. It holds the command line, its image plugin, the
C++ library and the Python module.")
# The library's shlibs file and ldconfig trigger (lintian's no-shlibs, lacks-ldconfig-trigger).
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_SOURCE_DIR}/packaging/triggers)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
  "libc6, libstdc++6, libgcc-s1, libembree3-3 (>= 3.13), libopenimageio2.4, libtbb12, libfmt9, libnettle8, libopenexr-3-1-30, libimath-3-1-29, libpng16-16, libepoxy0, libegl1, libegl-mesa0, libgl1-mesa-dri, fonts-dejavu-core, python3 (>= 3.11), python3 (<< 3.12), python3-numpy")
include(CPack)
