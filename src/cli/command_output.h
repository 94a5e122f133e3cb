// SPDX-License-Identifier: Apache-2.0
// What every subcommand prints the same way: the loader's warnings, and the
// machine-readable outputs that may go to standard output ("-").
#pragma once

#include <string>

#include "scene/scene.h"

namespace shadecast::cli {

// Each warning names its file (and line) itself: the OBJ's, or the MTL's it read.
void print_warning(const std::string& warning);
void print_warnings(const Scene& scene);

// `code`, once what the command printed has reached standard output; else the error
// said and exit_bad_input (a full disk or a closed pipe is no exit 0). Flushes both
// stdio and std::cout (CLI11's --help and --version go there).
int flushed_stdout(int code);

// "-": standard output, else the file, written whole or not at all.
void write_machine_output(const std::string& path, const std::string& text);

}  // namespace shadecast::cli
