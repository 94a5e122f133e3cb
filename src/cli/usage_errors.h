// SPDX-License-Identifier: Apache-2.0
// The command line's one usage-error style: CLI11's error said as every other error is,
// with the nearest spelling of an unknown command or option ("did you mean ...?").
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "shadecast/base/named_values.h"

namespace shadecast::cli {

// The subcommands' names, in the order they were registered.
std::vector<std::string> subcommand_names(const CLI::App& app);

// CLI11's error `e` for argv, in shadecast's style, naming what the user most likely meant.
std::string usage_error(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv);

}  // namespace shadecast::cli
