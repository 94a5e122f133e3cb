// SPDX-License-Identifier: Apache-2.0
#include "cli/usage_errors.h"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace shadecast::cli {
namespace {

std::vector<std::string> option_names(const CLI::App& sub) {
  std::vector<std::string> out;
  for (const CLI::Option* o : sub.get_options()) {
    for (const std::string& n : o->get_lnames()) out.push_back("--" + n);
    for (const std::string& n : o->get_snames()) out.push_back("-" + n);
  }
  return out;
}

std::string did_you_mean(const std::string& typed, const std::vector<std::string>& names) {
  const std::string best = closest_name(typed, names);
  return best.empty() ? "" : fmt::format(" (did you mean {}?)", best);
}

// What users of other tools type for shadecast's two top-level options: `-V` and `-v`
// (many tools' short version flag), `version` as git has it, and `help` followed by
// more than one command (`help COMMAND` itself is answered by options.cpp). Typos of
// the options themselves ("--verison") are found by their spelling.
constexpr std::pair<std::string_view, std::string_view> top_level_habits[] = {
    {"-V", "--version"}, {"-v", "--version"}, {"version", "--version"}, {"-help", "--help"}, {"help", "--help"}};

// The suggestion for `typed` in front of any command: a habit of another tool, or the
// nearest of `names` (the commands, or the top-level options).
std::string top_level_hint(const std::string& typed, const std::vector<std::string>& names) {
  for (const auto& [habit, meant] : top_level_habits)
    if (typed == habit) return fmt::format(" (did you mean {}?)", meant);
  return did_you_mean(typed, names);
}

}  // namespace

std::vector<std::string> subcommand_names(const CLI::App& app) {
  std::vector<std::string> out;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) out.push_back(sub->get_name());
  return out;
}

// CLI11's error in shadecast's one style, with what the user most likely meant: an
// unknown command or option is named with its nearest spelling.
std::string usage_error(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  const std::vector<std::string> commands = subcommand_names(app);
  const std::string listed = fmt::format("the commands are {}", fmt::join(commands, ", "));
  if (argc < 2) return fmt::format("no command given; {}", listed);
  const std::string first = argv[1];
  if (first[0] != '-' && std::find(commands.begin(), commands.end(), first) == commands.end())
    return fmt::format("unknown command \"{}\"{}; {}", first, top_level_hint(first, commands), listed);
  if (first[0] == '-') {
    const std::vector<std::string> known = option_names(app);
    const std::string name = first.substr(0, first.find('='));
    if (std::find(known.begin(), known.end(), name) == known.end())
      return fmt::format("unknown option {}{}; {}", name, top_level_hint(name, known), listed);
    return fmt::format("{}; {}", e.what(), listed);
  }
  const CLI::App& sub = *app.get_subcommand(first);
  const std::vector<std::string> known = option_names(sub);
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--") break;
    if (arg.size() < 2 || arg[0] != '-' || (arg[1] != '-' && std::isdigit(static_cast<unsigned char>(arg[1])))) continue;
    const std::string name = arg.substr(0, arg.find('='));
    if (name == "-h" || name == "--help" || std::find(known.begin(), known.end(), name) != known.end()) continue;
    return fmt::format("{}: unknown option {}{}", first, name, did_you_mean(name, known));
  }
  return fmt::format("{}: {}", first, e.what());
}

}  // namespace shadecast::cli
