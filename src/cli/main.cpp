// SPDX-License-Identifier: Apache-2.0
// shadecast's command line: parse and check the whole command line, start loading the
// image plugin when the command needs it (it overlaps the scene's parse), run the one subcommand asked for, and
// turn any error into one message and a non-zero exit. The subcommands are in
// commands.cpp; no part of the equation is here.
#include <cstdio>
#include <new>
#include <variant>

#include <fmt/format.h>

#include "base/allocator.h"
#include "base/atomic_file.h"
#include "cli/command_output.h"
#include "cli/commands.h"
#include "cli/exit_codes.h"

namespace sc = shadecast;

int main(int argc, char** argv) {
  // Huge arrays stay on the heap once faulted in (allocator.h): measured on a
  // 1M-triangle OBJ, the parse 12% faster (bench/RESULTS.md, time to image).
  sc::keep_freed_memory();
  sc::remove_temporary_files_on_signals();
  sc::ignore_file_size_signal();  // over `ulimit -f`: EFBIG, a message and no file left
  try {
    const auto parsed = sc::cli::parse_command_line(argc, argv);
    if (const int* exit_code = std::get_if<int>(&parsed)) return *exit_code;
    const sc::cli::Command& command = std::get<sc::cli::Command>(parsed);
    sc::ImagePlugin images;
    if (sc::cli::needs_image_plugin(command)) images.start();  // hidden behind the scene's parse
    const int code = std::visit(
        [&](const auto& c) -> int {
          using C = std::decay_t<decltype(c)>;
          if constexpr (std::is_same_v<C, sc::cli::RenderCommand>) return sc::cli::run_render(c, images);
          else if constexpr (std::is_same_v<C, sc::cli::InfoCommand>) return sc::cli::run_info(c);
          else if constexpr (std::is_same_v<C, sc::cli::SheetCommand>) return sc::cli::run_sheet(c, images);
          else if constexpr (std::is_same_v<C, sc::cli::ValidateCommand>) return sc::cli::run_validate(c, images);
          else if constexpr (std::is_same_v<C, sc::cli::AssembleCommand>) return sc::cli::run_assemble(c);
          else if constexpr (std::is_same_v<C, sc::cli::SceneCommand>) return sc::cli::run_scene(c);
          else return sc::cli::run_mesh(c);
        },
        command);
    // What a command printed (info's description, validate's table) must have reached
    // stdout: a full disk or a closed pipe is an error, not exit 0.
    return sc::cli::flushed_stdout(code);
  } catch (const std::bad_alloc&) {
    // What the up-front estimate (commands.cpp) did not foresee: a limit below what
    // the machine reports, or another process taking the memory meanwhile.
    fmt::print(stderr, "shadecast: error: out of memory (the input needs more memory than this process may use)\n");
    return sc::cli::exit_bad_input;
  } catch (const std::exception& e) {
    fmt::print(stderr, "shadecast: error: {}\n", e.what());
    return sc::cli::exit_bad_input;
  }
}
