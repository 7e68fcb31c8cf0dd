#pragma once
// Command-line checks shared by gran-sim and gran-analyze: misspelt options and config keys,
// named with the nearest real one, and input files that must exist. CLI11 alone does not name them
// well: an unknown `--rmx 10` leaves `10` to a positional FILE whose existence check fails first,
// so the message is about a file called "10". Header-only, like command_line.hpp, so that
// gran::formats does not depend on CLI11.

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <cstddef>
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

#include "gran/formats/progress.hpp"

namespace gran::formats {

namespace detail {

/// Levenshtein distance, case-insensitive (a typo in case is still a typo of that option).
inline std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      const std::size_t next = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = row[j];
      row[j] = next;
    }
  }
  return row[b.size()];
}

/// "--name" or "-n" for every named option of `app` (help included).
inline std::vector<std::string> option_spellings(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* opt : app.get_options()) {
    for (const std::string& name : opt->get_lnames()) names.push_back("--" + name);
    for (const std::string& name : opt->get_snames()) names.push_back("-" + name);
  }
  return names;
}

inline const CLI::Option* find_option(const CLI::App& app, const std::string& spelling) {
  for (const CLI::Option* opt : app.get_options()) {
    for (const std::string& name : opt->get_lnames()) {
      if (spelling == "--" + name) return opt;
    }
    for (const std::string& name : opt->get_snames()) {
      if (spelling == "-" + name) return opt;
    }
  }
  return nullptr;
}

/// A token that is a value, not an option: a negative number or a slice such as -10: or -5.
inline bool looks_like_value(const std::string& token) {
  return token.size() < 2 || std::isdigit(static_cast<unsigned char>(token[1])) != 0 ||
         token[1] == '.' || token[1] == ':';
}

}  // namespace detail

/// "; did you mean X?" for the candidate nearest to `typed`, or "" if none is near: within a
/// third of the typed length (at least 1, at most 3 edits), so that a suggestion is a likely
/// typo and not just the shortest name.
inline std::string did_you_mean(const std::string& typed, const std::vector<std::string>& names) {
  const std::size_t limit = std::clamp<std::size_t>(typed.size() / 3, 1, 3);
  std::string best;
  std::size_t best_distance = limit + 1;
  for (const std::string& name : names) {
    const std::size_t d = detail::edit_distance(typed, name);
    if (d < best_distance) {
      best_distance = d;
      best = name;
    }
  }
  return best.empty() ? std::string() : "; did you mean " + best + "?";
}

/// Throws std::invalid_argument naming the first argument that looks like an option but is
/// none of `app`'s (or, when a subcommand of `app` is named, none of that subcommand's), with
/// the nearest real option. To be called before `app.parse`; arguments after `--` and the value
/// that follows an option taking one are not looked at.
/// Opens /dev/null on any of stdin, stdout and stderr that the caller left closed (`2>&-`), so
/// that no file the program opens later (an output's lock) becomes fd 2 and receives messages.
inline void open_closed_standard_streams() {
  for (const int fd : {STDIN_FILENO, STDOUT_FILENO, STDERR_FILENO}) {
    if (::fcntl(fd, F_GETFD) >= 0) continue;
    const int opened = ::open("/dev/null", fd == STDIN_FILENO ? O_RDONLY : O_WRONLY);
    if (opened >= 0 && opened != fd) {
      ::dup2(opened, fd);
      ::close(opened);
    }
  }
}

inline void refuse_unknown_options(const CLI::App& app, int argc, const char* const* argv) {
  const CLI::App* scope = &app;
  std::string where;  // " in <subcommand>", once one is named
  for (int k = 1; k < argc; ++k) {
    const std::string token = argv[k];
    if (token == "--") return;
    if (token.empty() || token[0] != '-' || detail::looks_like_value(token)) {
      if (scope == &app && !token.empty() && token[0] != '-') {
        // The first bare word names the subcommand, if the app has one by that name.
        for (const CLI::App* sub : app.get_subcommands({})) {
          if (sub->check_name(token)) {
            scope = sub;
            where = " of " + token;
          }
        }
      }
      continue;
    }
    const std::string name = token.substr(0, token.find('='));
    const CLI::Option* opt = detail::find_option(*scope, name);
    if (opt == nullptr && scope != &app) opt = detail::find_option(app, name);  // --version
    if (opt == nullptr) {
      throw std::invalid_argument("unknown option " + name + where +
                                  did_you_mean(name, detail::option_spellings(*scope)) +
                                  " (--help lists them)");
    }
    if (opt->get_expected_max() > 0 && name.size() == token.size()) ++k;  // skip its value
  }
}

/// --progress SECONDS and -q,--quiet, the same on gran-sim and every gran-analyze command:
/// switches `options` on, sets its interval (a negative or non-finite one is refused, exit 2),
/// and --quiet switches it off. `quiet_help` says what else --quiet silences.
inline void add_progress_options(CLI::App& app, ProgressOptions& options,
                                 const std::string& quiet_help) {
  options.enabled = true;
  app.add_option("--progress", options.interval_seconds,
                 "seconds between progress lines (rate and ETA) on stderr when it is not a "
                 "terminal, e.g. a log file; 0: a line at every update. On a terminal the line "
                 "is redrawn in place at least once a second")
      ->check(CLI::Validator(
          [](const std::string& text) {
            double seconds = 0.0;
            if (!CLI::detail::lexical_cast(text, seconds)) {
              return "expected a number of seconds >= 0, found '" + text + "'";
            }
            const std::string problem = progress_seconds_problem(seconds);
            return problem.empty() ? problem : problem + ", found '" + text + "'";
          },
          ""))
      ->type_name("SECONDS")
      ->capture_default_str();
  app.add_flag_callback(
      "-q,--quiet", [&options] { options.enabled = false; }, quiet_help);
}

/// A TOML config reader for options spelt with dashes: it reads `target_temperature` as
/// `target-temperature` (TOML's usual spelling), and refuses a key that names no option of
/// `app`, with the nearest option. CLI11's own refusal of extras says only "INI was not able to
/// parse", without the file or a suggestion.
class DashedConfig : public CLI::ConfigTOML {
 public:
  explicit DashedConfig(const CLI::App& app) : app_(&app) {}

  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override {
    std::vector<CLI::ConfigItem> parsed = CLI::ConfigTOML::from_config(input);
    std::vector<std::string> keys;
    for (const CLI::Option* opt : app_->get_options()) {
      if (opt->get_configurable()) {
        for (const std::string& name : opt->get_lnames()) keys.push_back(name);
      }
    }
    for (CLI::ConfigItem& item : parsed) {
      if (!item.parents.empty()) {
        throw CLI::ConfigError("section [" + item.parents.front() +
                               "]: gran's config files have no sections; write the keys at "
                               "the top level");
      }
      std::replace(item.name.begin(), item.name.end(), '_', '-');
      if (std::find(keys.begin(), keys.end(), item.name) == keys.end()) {
        throw CLI::ConfigError("unknown key '" + item.name + "'" + did_you_mean(item.name, keys));
      }
    }
    return parsed;
  }

 private:
  const CLI::App* app_;
};

/// Validator for an input file named on the command line: a missing one is a bad command line
/// (exit 2 in every program), named the same way everywhere; a file that exists but does not
/// hold what is needed is a bad file (exit 3), found by the reader.
inline CLI::Validator existing_input_file() {
  return CLI::Validator(
      [](std::string& path) -> std::string {
        struct stat info {};
        if (::stat(path.c_str(), &info) != 0) return path + ": no such file";
        if (S_ISDIR(info.st_mode)) return path + ": a directory, not a file";
        return {};
      },
      "FILE");
}

}  // namespace gran::formats
