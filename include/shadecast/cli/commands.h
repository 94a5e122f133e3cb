// One function per subcommand, each the pipeline load -> prepare -> render -> write,
// entered once. They return the process's exit code and throw on bad input (main()
// turns the exception into one message and exit 1).
#pragma once

#include "shadecast/cli/options.h"
#include "shadecast/io/image_plugin.h"

namespace shadecast::cli {

int run_render(const RenderCommand& c, ImagePlugin& images);
int run_info(const InfoCommand& c);
int run_sheet(const SheetCommand& c, ImagePlugin& images);
int run_validate(const ValidateCommand& c, ImagePlugin& images);
int run_mesh(const MeshCommand& c);
int run_assemble(const AssembleCommand& c, ImagePlugin& images);

}  // namespace shadecast::cli
