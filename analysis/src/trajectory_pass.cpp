#include "gran/analysis/trajectory_pass.hpp"

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <variant>

#include "gran/analysis/output_path.hpp"
#include "gran/analysis/provenance.hpp"
#include "gran/formats/error.hpp"

namespace gran::analysis {

TrajectoryInput::TrajectoryInput(const std::filesystem::path& path, std::size_t run,
                                 const formats::ProgressOptions& progress, std::size_t threads)
    : reader_(path),
      file_(path.string()),
      run_(run),
      progress_(progress),
      threads_(std::max<std::size_t>(1, threads)) {}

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

formats::Parameters frame_attributes(const TrajectoryInput& input, const std::string& selection,
                                     std::span<const std::size_t> frames) {
  const std::vector<double>& times = input.reader().times();
  return {{"frames_used", static_cast<std::int64_t>(frames.size())},
          {"frame_selection", selection},
          {"first_frame", static_cast<std::int64_t>(frames.front())},
          {"last_frame", static_cast<std::int64_t>(frames.back())},
          {"first_time", times[frames.front()]},
          {"last_time", times[frames.back()]}};
}

const formats::Frame& FrameCache::get(std::size_t index) {
  auto it = frames_.find(index);
  if (it == frames_.end()) {
    formats::Frame frame =
        read([index](const formats::TrajectoryReader& reader) { return reader.read_frame(index); });
    it = frames_.emplace(index, std::move(frame)).first;
  }
  return it->second;
}

void FrameCache::forget_before(std::size_t index) {
  frames_.erase(frames_.begin(), frames_.lower_bound(index));
}

void for_each_frame(const TrajectoryInput& input, std::span<const std::size_t> frames,
                    const std::function<void(std::size_t, FrameCache&)>& visit) {
  FrameCache cache(input);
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

std::size_t available_threads() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    return static_cast<std::size_t>(std::max(1, CPU_COUNT(&set)));
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

namespace {

/// Thrown into a piece when another piece has failed: its remaining samples would be discarded.
struct PassStopped {};

}  // namespace

std::size_t for_each_piece(
    const TrajectoryInput& input, std::size_t count, std::size_t threads, const std::string& what,
    std::size_t total,
    const std::function<void(std::size_t, std::size_t, std::size_t, FrameCache&,
                             const std::function<void(std::size_t)>&)>& visit) {
  const std::size_t pieces = std::max<std::size_t>(1, std::min(threads, count));
  formats::ProgressMeter meter(input.progress(), input.file() + ": ");
  std::mutex progress_lock;
  std::size_t done = 0;
  std::atomic<bool> failed{false};
  const std::function<void(std::size_t)> tick = [&](std::size_t amount) {
    if (failed.load()) throw PassStopped{};
    const std::lock_guard lock(progress_lock);
    done += amount;
    if (meter.due())
      meter.show(formats::count_progress(what, done, total, meter.elapsed_seconds()));
  };
  std::vector<std::exception_ptr> failures(pieces);
  const auto run = [&](std::size_t piece) {
    try {
      FrameCache cache(input);
      visit(piece, count * piece / pieces, count * (piece + 1) / pieces, cache, tick);
    } catch (const PassStopped&) {
    } catch (...) {
      failures[piece] = std::current_exception();
      failed = true;
    }
  };
  {
    std::vector<std::jthread> workers;
    for (std::size_t piece = 1; piece < pieces; ++piece) workers.emplace_back(run, piece);
    run(0);
  }
  for (const auto& failure : failures) {
    if (failure) std::rethrow_exception(failure);
  }
  return pieces;
}

std::vector<std::size_t> merged_frames(const TrajectoryInput& input) {
  std::vector<std::size_t> frames;
  const auto& parts = input.parts();
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const formats::PartialInput& part = *parts[k].input;
    if (static_cast<std::size_t>(part.samples.back()) >= input.info().frame_count) {
      throw formats::FormatError(parts[k].file, "/",
                                 "expected frames of " + input.file() + " below its " +
                                     std::to_string(input.info().frame_count) + " frames, found " +
                                     std::to_string(part.samples.back()));
    }
    if (!frames.empty() && static_cast<std::size_t>(part.samples.front()) <= frames.back()) {
      throw std::invalid_argument(
          parts[k].file + ": frames " + std::to_string(part.samples.front()) + " to " +
          std::to_string(part.samples.back()) + " of " + input.file() + " overlap those of " +
          parts[k - 1].file + " (to frame " + std::to_string(frames.back()) + ")");
    }
    for (const std::int64_t f : part.samples) frames.push_back(static_cast<std::size_t>(f));
  }
  return frames;
}

ComputeState part_state(const TrajectoryInput& input, std::size_t k) {
  const formats::PartialInput& part = *input.parts().at(k).input;
  ComputeState state{part.series, part.arrays, part.attributes};
  state.attributes.erase("frame_selection");
  state.attributes.erase("source_seed");
  return state;
}

std::string merged_selection_text(const TrajectoryInput& input,
                                  std::span<const std::size_t> frames) {
  const std::size_t step = frames.size() > 1 ? frames[1] - frames[0] : 1;
  bool even = true;
  for (std::size_t k = 1; k < frames.size(); ++k) even = even && frames[k] - frames[k - 1] == step;
  if (even) {
    return std::to_string(frames.front()) + ":" + std::to_string(frames.back() + 1) + ":" +
           std::to_string(step);
  }
  std::string text;
  for (const auto& part : input.parts()) {
    const auto it = part.input->attributes.find("frame_selection");
    const std::string own =
        it != part.input->attributes.end() && std::holds_alternative<std::string>(it->second)
            ? std::get<std::string>(it->second)
            : "?";
    if (!text.empty()) text += " + ";
    text += own;
  }
  return text;
}

formats::PartialInput FileAnalysis::partial(const TrajectoryInput& /*input*/) const {
  throw std::invalid_argument("--partial: not supported by this analysis");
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
    const std::vector<TrajectoryInput>& inputs, const std::string& selection,
    const std::vector<std::vector<std::size_t>>& frames) {
  formats::Parameters attributes = seeds_attributes(inputs);
  formats::Parameters frame = frame_attributes(inputs.front(), selection, frames.front());
  frame.merge(attributes);  // the seeds' source_file over the first seed's
  std::size_t used = 0;
  for (const auto& f : frames) used += f.size();
  frame["frames_used"] = static_cast<std::int64_t>(used);
  return frame;
}

namespace {

/// The seed a file stores, as text ("" if none): with the frame count, what tells a merge that
/// a file is not the one a part was made of.
std::string stored_seed(const TrajectoryInput& input) {
  const auto seed = input.reader().parameter("seed");
  if (!seed) return {};
  return std::visit(
      [](const auto& v) {
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::string>) {
          return v;
        } else {
          return std::to_string(v);
        }
      },
      *seed);
}

/// Throws std::invalid_argument naming the part and the file if the file has changed since
/// the part read it: another frame count (resumed, or replaced) or another stored seed.
void require_unchanged(const std::string& part_file, const formats::PartialInput& part,
                       const TrajectoryInput& input) {
  const auto frames = static_cast<std::int64_t>(input.info().frame_count);
  if (part.source_frames != frames) {
    throw std::invalid_argument(part_file + ": made when " + input.file() + " had " +
                                std::to_string(part.source_frames) + " frames; it has " +
                                std::to_string(frames) +
                                " now (resumed or replaced): make the parts again");
  }
  const auto seed = part.attributes.find("source_seed");
  if (seed != part.attributes.end() && std::get<std::string>(seed->second) != stored_seed(input)) {
    throw std::invalid_argument(part_file + ": made of " + input.file() + " with seed " +
                                std::get<std::string>(seed->second) + "; it holds seed " +
                                stored_seed(input) + " now (replaced): make the parts again");
  }
}

/// The partial results of a merge, read once; each input's parts are attached to it.
class MergeParts {
 public:
  explicit MergeParts(const PassConfig& pass) {
    for (const auto& path : pass.pass.parts) {
      parts_.emplace_back(path.string(), formats::read_partial(path));
      if (parts_.back().second.kind != pass.kind) {
        throw std::invalid_argument(path.string() + ": a partial result of " +
                                    parts_.back().second.kind + ", not of " + pass.kind);
      }
    }
  }

  /// Attaches to `input` the parts' samples of its file, in order of their first frame.
  /// Throws std::invalid_argument naming a part without them.
  void attach(TrajectoryInput& input) const {
    if (parts_.empty()) return;
    std::vector<TrajectoryInput::Part> mine;
    for (const auto& [file, partial] : parts_) {
      const auto it = std::find_if(partial.inputs.begin(), partial.inputs.end(),
                                   [&](const auto& p) { return p.source_file == input.file(); });
      if (it == partial.inputs.end()) {
        throw std::invalid_argument(file + ": expected samples of " + input.file() +
                                    ", found none (the parts must share their input files)");
      }
      require_unchanged(file, *it, input);
      mine.push_back({file, &*it});
    }
    std::sort(mine.begin(), mine.end(), [](const auto& a, const auto& b) {
      return a.input->samples.front() < b.input->samples.front();
    });
    input.set_parts(std::move(mine));
  }

 private:
  std::vector<std::pair<std::string, formats::PartialResult>> parts_;
};

}  // namespace

formats::ResultSet analyze_files(const FileAnalysis& analysis, const PassConfig& pass,
                                 std::ostream& summary) {
  if (pass.inputs.empty()) throw std::invalid_argument(pass.kind + ": expected at least one FILE");
  const MergeParts parts(pass);
  formats::ResultSet results;
  results.kind = pass.kind;
  results.provenance = result_provenance(pass.command_line, pass.inputs);
  if (!pass.pass.parts.empty()) {
    std::string list;
    for (const auto& part : pass.pass.parts) {
      if (!list.empty()) list += ' ';
      list += part.string();
    }
    results.provenance["merged_parts"] = list;
  }
  const auto open = [&](std::size_t k, std::size_t run) {
    TrajectoryInput input(pass.inputs[k], run, pass.progress, pass.pass.threads);
    parts.attach(input);
    return input;
  };
  if (pass.ensemble) {
    const auto groups = group_by_state(pass.inputs);
    for (std::size_t g = 0; g < groups.size(); ++g) {
      std::vector<TrajectoryInput> inputs;
      for (std::size_t k : groups[g]) inputs.push_back(open(k, g));
      for (auto& table : analysis.analyze_ensemble(inputs, summary)) {
        results.tables.push_back(std::move(table));
      }
    }
    return results;
  }
  for (std::size_t k = 0; k < pass.inputs.size(); ++k) {
    const TrajectoryInput input = open(k, k);
    for (auto& table : analysis.analyze(input, summary)) results.tables.push_back(std::move(table));
  }
  return results;
}

formats::PartialResult partial_of(const FileAnalysis& analysis, const PassConfig& pass) {
  if (pass.inputs.empty()) throw std::invalid_argument(pass.kind + ": expected at least one FILE");
  formats::PartialResult partial;
  partial.kind = pass.kind;
  partial.command = pass.pass.arguments;
  partial.provenance = result_provenance(pass.command_line, pass.inputs);
  for (std::size_t k = 0; k < pass.inputs.size(); ++k) {
    TrajectoryInput input(pass.inputs[k], k, pass.progress, pass.pass.threads);
    input.set_partial();
    formats::PartialInput part = analysis.partial(input);
    if (const std::string seed = stored_seed(input); !seed.empty()) {
      part.attributes["source_seed"] = seed;
    }
    partial.inputs.push_back(std::move(part));
  }
  return partial;
}

namespace {

/// Refuses an -o that names one of the inputs or parts: writing it would destroy what is read.
void require_output_apart(const PassConfig& pass) {
  std::vector<std::filesystem::path> read = pass.inputs;
  read.insert(read.end(), pass.pass.parts.begin(), pass.pass.parts.end());
  for (const auto& path : read) {
    std::error_code error;
    if (std::filesystem::equivalent(pass.output, path, error)) {
      throw std::invalid_argument("-o " + pass.output.string() + ": is the input " + path.string() +
                                  "; give another output file");
    }
  }
}

}  // namespace

void run_pass(const FileAnalysis& analysis, const PassConfig& pass, std::ostream& summary) {
  check_output_path(pass.output);  // before any file is read
  require_output_apart(pass);
  if (pass.pass.partial && pass.output.extension() != ".h5") {
    throw std::invalid_argument("--partial: expected an output file ending in .h5, found " +
                                pass.output.string());
  }
  if (pass.pass.partial) {
    if (!pass.pass.parts.empty()) throw std::logic_error("a merge cannot write a partial result");
    const formats::PartialResult partial = partial_of(analysis, pass);
    formats::write_partial(pass.output, partial);
    std::size_t samples = 0;
    for (const auto& input : partial.inputs) samples += input.samples.size();
    summary << "gran-analyze " << pass.kind << ": wrote " << pass.output.string()
            << " (partial result: " << samples << " frame(s) of " << partial.inputs.size()
            << " file(s); gran-analyze merge joins parts)\n";
    return;
  }
  const formats::ResultSet results = analyze_files(analysis, pass, summary);
  formats::write_results(pass.output, results);
  summary << "gran-analyze " << pass.kind << ": wrote " << pass.output.string() << " ("
          << results.tables.size() << " table(s))\n";
}

}  // namespace gran::analysis
