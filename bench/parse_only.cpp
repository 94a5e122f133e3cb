// A process that only parses an OBJ with tinyobjloader, with shadecast's options: the
// baseline of bench/targets' time-to-image ratio.
#include <cstdio>

#include <tiny_obj_loader.h>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  tinyobj::ObjReader reader;
  tinyobj::ObjReaderConfig config;
  config.triangulate = false;
  config.vertex_color = false;
  if (!reader.ParseFromFile(argv[1], config)) return 1;
  std::printf("%zu vertices\n", reader.GetAttrib().vertices.size() / 3);
  return 0;
}
