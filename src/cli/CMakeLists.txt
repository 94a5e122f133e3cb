# cli/: the shadecast program: the command line parsed into a Command, one run_* per subcommand.
# SPDX-License-Identifier: Apache-2.0
add_executable(shadecast main.cpp options.cpp option_checks.cpp render_arguments.cpp usage_errors.cpp
  command_output.cpp render_command.cpp validate_command.cpp info_command.cpp sheet_command.cpp mesh_command.cpp
  assemble_command.cpp scene_command.cpp plugin_need.cpp progress.cpp unused_options.cpp
  machine_output.cpp)
target_link_libraries(shadecast PRIVATE shadecast_core CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(shadecast PRIVATE SHADECAST_VERSION="${PROJECT_VERSION}")
add_dependencies(shadecast shadecast_image_plugin shadecast_texture_plugin)
if(SHADECAST_HAVE_GL)
  target_link_libraries(shadecast PRIVATE shadecast_validate_gl)
  target_compile_definitions(shadecast PRIVATE SHADECAST_HAVE_GL=1)
endif()
set_target_properties(shadecast PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS shadecast RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
