#include "cli/command_line_help.hpp"

#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/closest_name.hpp"

namespace bipedsim {
namespace {

// "bipedsim tune servo": the command's words from the top.
std::string command_path(const CLI::App& app) {
  const CLI::App* parent = app.get_parent();
  return parent == nullptr ? app.get_name() : command_path(*parent) + " " + app.get_name();
}

// The "Usage: ..." line of the command's help.
std::string usage_line(const CLI::App& app) {
  const CLI::App* parent = app.get_parent();
  const std::string help = app.help(parent == nullptr ? "" : command_path(*parent));
  const std::size_t start = help.find("Usage:");
  if (start == std::string::npos) return {};
  const std::size_t end = help.find('\n', start);
  return help.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

std::string with_usage(const std::string& what, const CLI::App& at) {
  const std::string usage = usage_line(at);
  return what + (usage.empty() ? "" : "\n" + usage) + "\nRun '" + command_path(at) +
         " --help' for more.";
}

std::string suggestion(std::string_view name, const std::vector<std::string>& known) {
  const std::vector<std::string_view> views(known.begin(), known.end());
  const std::string_view best = closest_name(name, views);
  return best.empty() ? std::string() : fmt::format("; did you mean '{}'?", best);
}

// The option `name` ("--kp", "-o") of `at` or of a command above it, or nullptr.
const CLI::Option* find_option(const CLI::App& at, const std::string& name) {
  for (const CLI::App* app = &at; app != nullptr; app = app->get_parent())
    if (const CLI::Option* option = app->get_option_no_throw(name)) return option;
  return nullptr;
}

std::vector<std::string> option_names(const CLI::App& at) {
  std::vector<std::string> names;
  for (const CLI::Option* option : at.get_options()) {
    for (const std::string& l : option->get_lnames()) names.push_back("--" + l);
    for (const std::string& s : option->get_snames()) names.push_back("-" + s);
  }
  return names;
}

// The subcommand of `at` named `word`, or nullptr.
const CLI::App* find_subcommand(const CLI::App& at, const std::string& word) {
  for (const CLI::App* sub : const_cast<CLI::App&>(at).get_subcommands({}))
    if (sub->check_name(word)) return sub;
  return nullptr;
}

std::vector<std::string> subcommand_names(const CLI::App& at) {
  std::vector<std::string> names;
  for (const CLI::App* sub : const_cast<CLI::App&>(at).get_subcommands({}))
    names.push_back(sub->get_name());
  return names;
}

}  // namespace

std::string explain_command_line(const CLI::App& app, int argc, const char* const* argv) {
  const CLI::App* at = &app;
  bool positionals_open = false;  // a word that is no command is the command's own positional
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word == "--") break;
    if (word.size() > 1 && word[0] == '-') {
      const std::string name = word.substr(0, word.find('='));
      const CLI::Option* option = find_option(*at, name);
      if (option == nullptr)
        return with_usage(fmt::format("unknown option '{}' for '{}'{}", name, command_path(*at),
                                      suggestion(name, option_names(*at))),
                          *at);
      if (name == "--set" && word.find('=') == std::string::npos && i + 2 < argc &&
          std::string_view(argv[i + 1]).find('=') == std::string_view::npos &&
          argv[i + 2][0] != '-')
        return with_usage(fmt::format("'--set {0} {1}': write --set {0}={1}", argv[i + 1],
                                      argv[i + 2]),
                          *at);
      if (word.find('=') == std::string::npos && option->get_items_expected_min() > 0) ++i;
      continue;
    }
    if (const CLI::App* sub = find_subcommand(*at, word)) {
      at = sub;
      positionals_open = false;
      continue;
    }
    if (at->get_require_subcommand_min() > 0 && !positionals_open) {
      const std::vector<std::string> commands = subcommand_names(*at);
      std::string hint = suggestion(word, commands);
      if (hint.empty()) hint = fmt::format(" (its commands: {})", fmt::join(commands, ", "));
      return with_usage(
          fmt::format("unknown command '{}' for '{}'{}", word, command_path(*at), hint), *at);
    }
    positionals_open = true;
  }
  return {};
}

}  // namespace bipedsim
