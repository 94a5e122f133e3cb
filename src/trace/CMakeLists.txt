# trace/: Embree's primary hits, the camera, the per-hit surface and the tile loop.
add_library(shadecast_trace STATIC accel.cpp camera.cpp exact_hit.cpp framebuffer.cpp render.cpp surface.cpp)
target_link_libraries(shadecast_trace PUBLIC shadecast_shade PRIVATE embree)
set_target_properties(shadecast_trace PROPERTIES POSITION_INDEPENDENT_CODE ON)
