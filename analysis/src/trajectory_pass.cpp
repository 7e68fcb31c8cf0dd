#include "gran/analysis/trajectory_pass.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "gran/analysis/output_path.hpp"
#include "gran/analysis/provenance.hpp"
#include "gran/formats/error.hpp"

namespace gran::analysis {

TrajectoryInput::TrajectoryInput(const std::filesystem::path& path, std::size_t run,
                                 const formats::ProgressOptions& progress)
    : reader_(path), file_(path.string()), run_(run), progress_(progress) {}

std::string TrajectoryInput::table_name(const std::string& table) const {
  return "run" + std::to_string(run_) + "/" + table;
}

void TrajectoryInput::require_frames(std::size_t minimum, const std::string& why) const {
  const std::size_t frames = info().frame_count;
  if (frames >= minimum) return;
  const std::string count = minimum == 1   ? "one frame"
                            : minimum == 2 ? "two frames"
                                           : std::to_string(minimum) + " frames";
  throw formats::FormatError(file_, info().particles_group + "/position",
                             "expected at least " + count + (why.empty() ? "" : " (" + why + ")") +
                                 ", found " + std::to_string(frames));
}

void TrajectoryInput::require_velocities(const std::string& why) const {
  if (info().has_velocity) return;
  throw formats::FormatError(
      file_, info().particles_group + "/velocity",
      "expected velocities" + (why.empty() ? "" : " " + why) + ", found none");
}

formats::Parameters TrajectoryInput::source_attributes() const {
  return {{"source_file", file_},
          {"particles", static_cast<std::int64_t>(info().particle_count)},
          {"box_x", info().first_box.x()},
          {"box_y", info().first_box.y()}};
}

FrameSelection::FrameSelection(const std::string& text) : range_(FrameRange::parse(text)) {}

FrameSelection FrameSelection::spread(std::size_t count) {
  FrameSelection selection(":");
  selection.range_.reset();
  selection.spread_ = std::max<std::size_t>(1, count);
  return selection;
}

namespace {

std::size_t spread_step(std::size_t frames, std::size_t count) {
  return std::max<std::size_t>(1, (frames + count - 1) / count);
}

}  // namespace

std::vector<std::size_t> FrameSelection::indices(const TrajectoryInput& input) const {
  const std::size_t frames = input.info().frame_count;
  FrameRange range;
  if (range_) {
    range = *range_;
  } else {
    range.step = static_cast<long>(spread_step(frames, spread_));
  }
  try {
    return range.indices(frames);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(input.file() + ": " + e.what());
  }
}

std::string FrameSelection::text(const TrajectoryInput& input) const {
  if (range_) return range_->to_string();
  const std::size_t frames = input.info().frame_count;
  return "0:" + std::to_string(frames) + ":" + std::to_string(spread_step(frames, spread_)) +
         " (default)";
}

formats::Parameters frame_attributes(const TrajectoryInput& input, const FrameSelection& selection,
                                     std::span<const std::size_t> frames) {
  const std::vector<double>& times = input.reader().times();
  return {{"frames_used", static_cast<std::int64_t>(frames.size())},
          {"frame_selection", selection.text(input)},
          {"first_frame", static_cast<std::int64_t>(frames.front())},
          {"last_frame", static_cast<std::int64_t>(frames.back())},
          {"first_time", times[frames.front()]},
          {"last_time", times[frames.back()]}};
}

const formats::Frame& FrameCache::get(std::size_t index) {
  auto it = frames_.find(index);
  if (it == frames_.end()) it = frames_.emplace(index, reader_.read_frame(index)).first;
  return it->second;
}

void FrameCache::forget_before(std::size_t index) {
  frames_.erase(frames_.begin(), frames_.lower_bound(index));
}

void for_each_frame(const TrajectoryInput& input, std::span<const std::size_t> frames,
                    const std::function<void(std::size_t, FrameCache&)>& visit) {
  FrameCache cache(input.reader());
  formats::ProgressMeter meter(input.progress(), input.file() + ": ");
  std::size_t done = 0;
  for (std::size_t f : frames) {
    try {
      visit(f, cache);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(input.file() + ": frame " + std::to_string(f) + ": " + e.what());
    }
    cache.forget_before(f + 1);
    ++done;
    if (meter.due())
      meter.show(formats::count_progress("frame", done, frames.size(), meter.elapsed_seconds()));
  }
}

const std::vector<std::string>& state_free_keys() {
  static const std::vector<std::string> keys{"seed",    "command_line", "config", "date",
                                             "resume/", "software/",    "stop/"};
  return keys;
}

std::string ensemble_help(const std::string& error_blocks) {
  std::string free;
  for (const auto& key : state_free_keys()) free += (free.empty() ? "" : ", ") + key;
  return "one table per state instead of per FILE (run0, run1, ... in order of each state's\n"
         "first FILE): files whose stored /parameters are equal apart from\n" +
         free + "\nare seeds of one state; errors from " + error_blocks +
         " within each seed; a file\nwithout stored parameters is refused";
}

formats::Parameters state_parameters(const TrajectoryInput& input) {
  formats::Parameters parameters = input.reader().parameters();
  if (parameters.empty()) {
    throw formats::FormatError(input.file(), "/parameters",
                               "expected the stored run parameters that define a state "
                               "(--ensemble), found none");
  }
  std::erase_if(parameters, [](const auto& entry) {
    const std::string& key = entry.first;
    return std::any_of(state_free_keys().begin(), state_free_keys().end(),
                       [&](const std::string& free) {
                         return free.back() == '/' ? key.starts_with(free) : key == free;
                       });
  });
  return parameters;
}

std::vector<std::vector<std::size_t>> group_by_state(
    const std::vector<std::filesystem::path>& inputs) {
  std::vector<formats::Parameters> states;
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const formats::Parameters state = state_parameters(TrajectoryInput(inputs[k], k));
    const auto at = std::find(states.begin(), states.end(), state);
    if (at == states.end()) {
      states.push_back(state);
      groups.push_back({k});
    } else {
      groups[static_cast<std::size_t>(at - states.begin())].push_back(k);
    }
  }
  return groups;
}

std::vector<formats::ResultTable> FileAnalysis::analyze_ensemble(
    const std::vector<TrajectoryInput>& /*inputs*/, std::ostream& /*summary*/) const {
  throw std::invalid_argument("--ensemble: not supported by this analysis");
}

formats::Parameters seeds_attributes(std::span<const TrajectoryInput> inputs) {
  formats::Parameters attributes = inputs.front().source_attributes();
  std::string files;
  for (std::size_t k = 0; k < inputs.size(); ++k) files += (k == 0 ? "" : " ") + inputs[k].file();
  attributes["source_file"] = files;
  attributes["seeds"] = static_cast<std::int64_t>(inputs.size());
  return attributes;
}

formats::Parameters ensemble_source_attributes(
    const std::vector<TrajectoryInput>& inputs, const FrameSelection& selection,
    const std::vector<std::vector<std::size_t>>& frames) {
  formats::Parameters attributes = seeds_attributes(inputs);
  formats::Parameters frame = frame_attributes(inputs.front(), selection, frames.front());
  frame.merge(attributes);  // the seeds' source_file over the first seed's
  std::size_t used = 0;
  for (const auto& f : frames) used += f.size();
  frame["frames_used"] = static_cast<std::int64_t>(used);
  return frame;
}

formats::ResultSet analyze_files(const FileAnalysis& analysis, const PassConfig& pass,
                                 std::ostream& summary) {
  if (pass.inputs.empty()) throw std::invalid_argument(pass.kind + ": expected at least one FILE");
  formats::ResultSet results;
  results.kind = pass.kind;
  results.provenance = result_provenance(pass.command_line, pass.inputs);
  if (pass.ensemble) {
    const auto groups = group_by_state(pass.inputs);
    for (std::size_t g = 0; g < groups.size(); ++g) {
      std::vector<TrajectoryInput> inputs;
      for (std::size_t k : groups[g]) inputs.emplace_back(pass.inputs[k], g, pass.progress);
      for (auto& table : analysis.analyze_ensemble(inputs, summary)) {
        results.tables.push_back(std::move(table));
      }
    }
    return results;
  }
  for (std::size_t k = 0; k < pass.inputs.size(); ++k) {
    const TrajectoryInput input(pass.inputs[k], k, pass.progress);
    for (auto& table : analysis.analyze(input, summary)) results.tables.push_back(std::move(table));
  }
  return results;
}

void run_pass(const FileAnalysis& analysis, const PassConfig& pass, std::ostream& summary) {
  check_output_path(pass.output);  // before any file is read
  const formats::ResultSet results = analyze_files(analysis, pass, summary);
  formats::write_results(pass.output, results);
  summary << "gran-analyze " << pass.kind << ": wrote " << pass.output.string() << " ("
          << results.tables.size() << " table(s))\n";
}

}  // namespace gran::analysis
