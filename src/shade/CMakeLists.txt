# shade/: the illumination equation, the interpolation, the pre-pass and the batch kernels.
# SPDX-License-Identifier: Apache-2.0
add_library(shadecast_shade STATIC features.cpp interpolation.cpp prepass.cpp scanline.cpp shading_kernel.cpp)
target_link_libraries(shadecast_shade PUBLIC shadecast_scene PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(shadecast_shade PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The batch kernels vectorise only where GCC may compute both sides of a select
# (if-conversion); -fno-trapping-math allows it. It changes no result: nothing here
# enables floating-point traps or reads the exception flags.
set_source_files_properties(shading_kernel.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
