// gran-analyze merge: joins the partial results of one analysis (CMD ... --frames A:B
// --partial) into the tables of one run over all their frames, by replaying the parts' command
// with their samples in place of the frames.

#include <algorithm>
#include <iostream>
#include <map>
#include <set>
#include <stdexcept>

#include "command.hpp"
#include "gran/formats/partial_result.hpp"

namespace gran::analysis::app {
namespace {

/// Options that may differ between parts (how a part ran, not what it computes), and whether
/// each takes a value.
const std::set<std::string> per_part_options{"--frames", "--output", "--threads", "--progress"};
const std::set<std::string> per_part_flags{"--partial", "--quiet"};

/// A part's command without the per-part options.
std::vector<std::string> shared_arguments(const std::vector<std::string>& command) {
  std::vector<std::string> kept;
  for (std::size_t k = 0; k < command.size(); ++k) {
    if (per_part_options.contains(command[k])) {
      ++k;
      continue;
    }
    if (!per_part_flags.contains(command[k])) kept.push_back(command[k]);
  }
  return kept;
}

/// A command's arguments by option: "FILE" for the positional inputs, each option's values in
/// order ("" for a flag). An option's values never start with "--" (effective_arguments gives
/// one `--name value` per value).
std::map<std::string, std::vector<std::string>> by_option(const std::vector<std::string>& command) {
  std::map<std::string, std::vector<std::string>> options;
  std::string current = "FILE";
  options[current];
  for (std::size_t k = 1; k < command.size(); ++k) {  // command[0] is the analysis
    if (command[k].starts_with("--")) {
      current = command[k];
      const bool flag = k + 1 == command.size() || command[k + 1].starts_with("--");
      if (flag) options[current].emplace_back();
      continue;
    }
    options[current].push_back(command[k]);
  }
  return options;
}

std::string values_text(const std::vector<std::string>& values) {
  if (values.empty()) return "not given";
  if (values.size() == 1 && values.front().empty()) return "given";
  std::string text;
  for (const auto& v : values) text += (text.empty() ? "" : " ") + v;
  return text;
}

/// Throws std::invalid_argument naming the part and the first option in which `other`'s
/// command differs from the first part's.
void require_same_command(const std::string& first_file, const std::vector<std::string>& first,
                          const std::string& file, const std::vector<std::string>& other) {
  const auto a = by_option(first);
  const auto b = by_option(other);
  std::set<std::string> names;
  for (const auto& [name, values] : a) names.insert(name);
  for (const auto& [name, values] : b) names.insert(name);
  for (const std::string& name : names) {
    const auto in_a = a.find(name);
    const auto in_b = b.find(name);
    const std::vector<std::string> none;
    const auto& va = in_a == a.end() ? none : in_a->second;
    const auto& vb = in_b == b.end() ? none : in_b->second;
    if (va == vb) continue;
    throw std::invalid_argument(
        file + ": " + name + " is " + values_text(vb) + ", " + values_text(va) + " in " +
        first_file +
        " (parts must come from one analysis of the same files with the same options, apart "
        "from --frames, --threads and --progress)");
  }
}

}  // namespace

void add_merge_command(CLI::App& app) {
  auto parts = std::make_shared<std::vector<std::filesystem::path>>();
  auto output = std::make_shared<std::filesystem::path>();
  auto pass = std::make_shared<PassOptions>();
  auto progress = std::make_shared<formats::ProgressOptions>();
  CLI::App* sub = app.add_subcommand(
      "merge",
      "Joins partial results (written by corr, structure, vortex or currents with a frame\n"
      "selection and the partial flag) into the tables of one run over all their frames: the same "
      "as the\n"
      "analysis run once with every part's frames. The parts must come from one analysis of\n"
      "the same files with the same options (only the frame selection, threads and progress\n"
      "may differ) and their frames must not overlap; their order does not matter. The input\n"
      "files are read again for their metadata, so they must still be where the parts found\n"
      "them.");
  sub->add_option("PART", *parts, "partial results (.h5) of one analysis")
      ->required()
      ->check(formats::existing_input_file());
  sub->add_option("-o,--output", *output, "result file: .h5 (HDF5) or .csv")->required();
  add_progress_options(*sub, *progress);
  add_pass_options(*sub, *pass, false);
  sub->callback([parts, output, pass, progress, sub] {
    std::vector<formats::PartialResult> read;
    for (const auto& part : *parts) read.push_back(formats::read_partial(part));
    const std::string first_file = parts->front().string();
    const std::vector<std::string> command = shared_arguments(read.front().command);
    for (std::size_t k = 1; k < read.size(); ++k) {
      if (read[k].kind != read.front().kind) {
        throw std::invalid_argument((*parts)[k].string() + ": a partial result of " + read[k].kind +
                                    ", " + first_file + " is of " + read.front().kind +
                                    " (parts must come from one analysis)");
      }
      require_same_command(first_file, command, (*parts)[k].string(),
                           shared_arguments(read[k].command));
    }
    std::vector<std::string> replay = command;
    replay.emplace_back("--merge-parts");
    for (const auto& part : *parts) replay.push_back(part.string());
    replay.insert(replay.end(),
                  {"--output", output->string(), "--threads", std::to_string(pass->threads)});
    if (!progress->enabled) {
      replay.emplace_back("--quiet");
    } else {
      replay.insert(replay.end(), {"--progress", std::to_string(progress->interval_seconds)});
    }
    CLI::App analysis{"gran-analyze"};
    analysis.require_subcommand(1);
    add_commands(analysis);
    std::reverse(replay.begin(), replay.end());  // CLI11 takes the arguments last first
    analysis.parse(replay);
  });
}

}  // namespace gran::analysis::app
