# textures/: libshadecast-textures.so, OpenImageIO's TextureSystem behind scene/texture_plugin.h.
add_library(shadecast_textures STATIC oiio_textures.cpp)
target_link_libraries(shadecast_textures PUBLIC shadecast_scene OpenImageIO::OpenImageIO)
set_target_properties(shadecast_textures PROPERTIES POSITION_INDEPENDENT_CODE ON)
shadecast_plugin_module(shadecast_textures shadecast_texture_plugin shadecast-textures texture_plugin_entry.cpp)
