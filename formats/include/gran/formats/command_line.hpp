#pragma once
// The effective command line of a CLI11 program, stored as provenance by gran-analyze and
// gran-sim: every option spelled out, given or defaulted, so that the line reproduces the run.
// It walks the options as CLI11's config_to_str does, but renders them as a command line.
// Header-only so that the gran::formats library does not depend on CLI11: only programs that
// link CLI11 include it.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

namespace gran::formats {

namespace detail {

/// `text` single-quoted for a POSIX shell unless it is made only of characters that need none.
inline std::string shell_word(const std::string& text) {
  const bool plain = !text.empty() && text.find_first_not_of(
                                          "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                          "0123456789_./:=+-,@%") == std::string::npos;
  if (plain) return text;
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace detail

/// The arguments of `app` after parsing, as a program would receive them: the names of the
/// subcommands below the program down to `app`, then `app`'s options in the order they were
/// declared. Positional values as given; flags when set; every other option with its values as
/// given, else with the default CLI11 captured (options without either are left out), one
/// `--name value` per value. Help and version flags, and options in the group "" (hidden),
/// are left out.
inline std::vector<std::string> effective_arguments(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* a = &app; a->get_parent() != nullptr; a = a->get_parent()) {
    names.push_back(a->get_name());
  }
  std::vector<std::string> arguments(names.rbegin(), names.rend());
  const auto options = app.get_options([&app](const CLI::Option* opt) {
    return opt != app.get_help_ptr() && opt != app.get_help_all_ptr() &&
           opt != app.get_version_ptr() && !opt->get_group().empty();
  });
  for (const CLI::Option* opt : options) {
    if (opt->get_positional() && !opt->nonpositional()) {
      for (const std::string& value : opt->results()) arguments.push_back(value);
      continue;
    }
    const std::string name = opt->get_lnames().empty() ? "-" + opt->get_snames().front()
                                                       : "--" + opt->get_lnames().front();
    if (opt->get_expected_max() == 0) {  // a flag
      if (opt->count() > 0) arguments.push_back(name);
      continue;
    }
    std::vector<std::string> values = opt->results();
    if (values.empty() && !opt->get_default_str().empty()) values = {opt->get_default_str()};
    for (const std::string& value : values) {
      arguments.push_back(name);
      arguments.push_back(value);
    }
  }
  return arguments;
}

/// The invocation of `app` after parsing: the program's name (without its directory), then
/// effective_arguments, each quoted for a POSIX shell where it needs it.
inline std::string effective_command_line(const CLI::App& app) {
  const CLI::App* root = &app;
  while (root->get_parent() != nullptr) root = root->get_parent();
  std::string line = std::filesystem::path(root->get_name()).filename().string();
  for (const std::string& argument : effective_arguments(app)) {
    line += ' ' + detail::shell_word(argument);
  }
  return line;
}

}  // namespace gran::formats
