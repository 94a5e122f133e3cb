// SPDX-License-Identifier: Apache-2.0
#include "cli/command_output.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>

#include <fmt/format.h>

#include "cli/exit_codes.h"

#include "cli/machine_output.h"
#include "job/scene_source.h"
#include "scene/scene_info.h"

namespace shadecast::cli {

void print_warning(const std::string& warning) { fmt::print(stderr, "shadecast: warning: {}\n", warning); }

void print_warnings(const Scene& scene) {
  for (const std::string& w : loader_warnings(scene)) print_warning(w);
}

int flushed_stdout(int code) {
  std::cout.flush();
  if (std::cout && std::fflush(stdout) == 0 && !std::ferror(stdout)) return code;
  fmt::print(stderr, "shadecast: error: cannot write to standard output ({})\n", std::strerror(errno));
  return exit_bad_input;
}

void write_machine_output(const std::string& path, const std::string& text) {
  if (path == stdin_path) fmt::print("{}", text);
  else write_text_file(path, text);
}

}  // namespace shadecast::cli
