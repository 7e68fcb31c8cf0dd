// gran-analyze merge: joins the partial results of one analysis (CMD ... --frames A:B
// --partial) into the tables of one run over all their frames, by replaying the parts' command
// with their samples in place of the frames.

#include <algorithm>
#include <iostream>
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

/// The option a token of a command belongs to: the nearest "--name" at or before it, or the
/// positional FILE list.
std::string option_at(const std::vector<std::string>& command, std::size_t k) {
  for (std::size_t j = std::min(k, command.size() - 1) + 1; j-- > 1;) {
    if (command[j].starts_with("--")) return command[j];
  }
  return "FILE";
}

/// Throws std::invalid_argument naming the part and the first option in which `other`'s
/// command differs from the first part's.
void require_same_command(const std::string& first_file, const std::vector<std::string>& first,
                          const std::string& file, const std::vector<std::string>& other) {
  if (first == other) return;
  std::size_t k = 0;
  while (k < first.size() && k < other.size() && first[k] == other[k]) ++k;
  const std::string option = option_at(k < other.size() ? other : first, k);
  const auto value = [&](const std::vector<std::string>& command) {
    return k < command.size() ? command[k] : std::string("nothing");
  };
  throw std::invalid_argument(
      file + ": " + option + " is " + value(other) + ", " + value(first) + " in " + first_file +
      " (parts must come from one analysis of the same files with the same options, apart from "
      "--frames, --threads and --progress)");
}

}  // namespace

void add_merge_command(CLI::App& app) {
  auto parts = std::make_shared<std::vector<std::filesystem::path>>();
  auto output = std::make_shared<std::filesystem::path>();
  auto pass = std::make_shared<PassOptions>();
  auto progress = std::make_shared<formats::ProgressOptions>();
  CLI::App* sub = app.add_subcommand(
      "merge",
      "Joins partial results (written by corr, structure or vortex with a frame selection and\n"
      "the partial flag) into the tables of one run over all their frames: the same as the\n"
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
        throw std::invalid_argument((*parts)[k].string() + ": a partial result of " +
                                    read[k].kind + ", " + first_file + " is of " +
                                    read.front().kind + " (parts must come from one analysis)");
      }
      require_same_command(first_file, command, (*parts)[k].string(),
                           shared_arguments(read[k].command));
    }
    std::vector<std::string> replay = command;
    replay.emplace_back("--merge-parts");
    for (const auto& part : *parts) replay.push_back(part.string());
    replay.insert(replay.end(), {"--output", output->string(), "--threads",
                                 std::to_string(pass->threads)});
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
