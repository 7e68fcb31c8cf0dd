#pragma once
// The pass over trajectory files that every gran-analyze analysis shares: open and check each
// input, select its frames (the --frames text parsed once, before any file is read), read them
// in order with the file and the frame named in any error, give every table the same source
// attributes, write one result file with its provenance and say so. An analysis plugs in as a
// FileAnalysis; its calculation is a compute object (compute.hpp) that takes plain frames and
// never needs this pass.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gran/analysis/frame_range.hpp"
#include "gran/formats/parameters.hpp"
#include "gran/formats/progress.hpp"
#include "gran/formats/result_writer.hpp"
#include "gran/formats/trajectory_reader.hpp"

namespace gran::analysis {

/// One input file, opened; run() is its position among the inputs (tables run<k>/...), and
/// progress() how the passes over its frames report (silent by default).
class TrajectoryInput {
 public:
  /// Throws formats::FormatError if the file cannot be read.
  TrajectoryInput(const std::filesystem::path& path, std::size_t run,
                  const formats::ProgressOptions& progress = {});

  [[nodiscard]] const formats::TrajectoryReader& reader() const { return reader_; }
  [[nodiscard]] const formats::TrajectoryInfo& info() const { return reader_.info(); }
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] std::size_t run() const { return run_; }
  [[nodiscard]] const formats::ProgressOptions& progress() const { return progress_; }
  /// "run<k>/<table>".
  [[nodiscard]] std::string table_name(const std::string& table) const;

  /// Throws formats::FormatError on <particles>/position ("expected at least one frame (why),
  /// found 0") if the file has fewer than `minimum` frames (1 or 2).
  void require_frames(std::size_t minimum, const std::string& why = {}) const;
  /// Throws formats::FormatError on <particles>/velocity ("expected velocities why, found
  /// none") if the file has none.
  void require_velocities(const std::string& why = {}) const;

  /// The attributes every table of this input carries: source_file, particles, box_x, box_y.
  [[nodiscard]] formats::Parameters source_attributes() const;

 private:
  formats::TrajectoryReader reader_;
  std::string file_;
  std::size_t run_;
  formats::ProgressOptions progress_;
};

/// A --frames selection: parsed once (malformed text fails before any file is read), then
/// resolved against each file.
class FrameSelection {
 public:
  /// `text` as start:stop:step (frame_range.hpp). Throws std::invalid_argument naming --frames.
  explicit FrameSelection(const std::string& text);
  /// About `count` frames spread over each file: every ceil(F / count)-th from the first.
  static FrameSelection spread(std::size_t count);

  /// The selected frame indices of `input`, in increasing order. Throws std::invalid_argument
  /// "file: --frames ...: ..." if the selection is empty or reaches outside the file.
  [[nodiscard]] std::vector<std::size_t> indices(const TrajectoryInput& input) const;
  /// The selection as stored in the tables: start:stop:step, or "0:F:S (default)" for spread.
  [[nodiscard]] std::string text(const TrajectoryInput& input) const;

 private:
  std::optional<FrameRange> range_;
  std::size_t spread_ = 0;
};

/// frames_used, frame_selection, first_frame, last_frame, first_time and last_time of the
/// frames `frames` (non-empty) of `input`.
[[nodiscard]] formats::Parameters frame_attributes(const TrajectoryInput& input,
                                                   const FrameSelection& selection,
                                                   std::span<const std::size_t> frames);

/// Reads the frames of one file on demand and keeps those a later call may still need (a
/// lagged analysis reads frame f + lag while at origin f).
class FrameCache {
 public:
  explicit FrameCache(const formats::TrajectoryReader& reader) : reader_(reader) {}
  const formats::Frame& get(std::size_t index);
  void forget_before(std::size_t index);

 private:
  const formats::TrajectoryReader& reader_;
  std::map<std::size_t, formats::Frame> frames_;
};

/// Calls visit(frame index, cache) for every frame of `frames` in order, dropping the cached
/// frames before each index once it is done, with a progress line as input.progress() asks
/// ("file: frame 40 of 100, 3.1 frames/s, ETA 19 s"). A std::invalid_argument thrown by visit
/// comes out as "file: frame k: what".
void for_each_frame(const TrajectoryInput& input, std::span<const std::size_t> frames,
                    const std::function<void(std::size_t, FrameCache&)>& visit);

/// The stored parameters that define a state: /parameters of `input` without the seed and the
/// entries that say how a run was made rather than what it simulates (state_free_keys). Throws
/// formats::FormatError on /parameters if the file has none (a foreign H5MD file): its state
/// is unknown, so it cannot join an ensemble.
[[nodiscard]] formats::Parameters state_parameters(const TrajectoryInput& input);

/// The keys, or key prefixes ending in '/', that state_parameters drops: seed, command_line,
/// config (the config text, which names the seed), date, resume/, software/, stop/ (how long a
/// seed ran: seeds of one state may differ in length).
[[nodiscard]] const std::vector<std::string>& state_free_keys();

/// The --help text of --ensemble: which parameters define a state, and that the errors come
/// from `error_blocks` (e.g. "--blocks blocks") within each seed.
[[nodiscard]] std::string ensemble_help(const std::string& error_blocks = "--blocks blocks");

/// One analysis of trajectory files: the tables of one input at a time, and under --ensemble
/// (analyses that support it) the tables of the seeds of one state together.
class FileAnalysis {
 public:
  virtual ~FileAnalysis() = default;
  /// The tables of `input` (named input.table_name(...)); a human summary on `summary`.
  virtual std::vector<formats::ResultTable> analyze(const TrajectoryInput& input,
                                                    std::ostream& summary) const = 0;
  /// The tables of the seeds `inputs` of one state (all with the same run()). Throws
  /// std::invalid_argument naming --ensemble unless the analysis supports ensembles.
  virtual std::vector<formats::ResultTable> analyze_ensemble(
      const std::vector<TrajectoryInput>& inputs, std::ostream& summary) const;
};

/// An analysis whose calculation is one compute object (compute.hpp) per file: the pass reads
/// the selected frames into it, and for an ensemble appends the seeds' objects, one series
/// each, so that the errors come from blocks within each seed.
template <class Compute>
class ComputeAnalysis : public FileAnalysis {
 public:
  explicit ComputeAnalysis(const std::string& frames) : frames_(frames) {}

  std::vector<formats::ResultTable> analyze(const TrajectoryInput& input,
                                            std::ostream& summary) const override {
    require(input);
    const std::vector<std::size_t> frames = frames_.indices(input);
    const Compute compute = accumulate(input, frames);
    formats::Parameters attributes = input.source_attributes();
    attributes.merge(frame_attributes(input, frames_, frames));
    return tables(compute, input, attributes, summary);
  }

  std::vector<formats::ResultTable> analyze_ensemble(const std::vector<TrajectoryInput>& inputs,
                                                     std::ostream& summary) const override {
    std::vector<std::vector<std::size_t>> frames;
    for (const auto& input : inputs) {
      require(input);
      frames.push_back(frames_.indices(input));
    }
    Compute ensemble = accumulate(inputs.front(), frames.front());
    for (std::size_t k = 1; k < inputs.size(); ++k)
      ensemble.append(accumulate(inputs[k], frames[k]));
    return tables(ensemble, inputs.front(), ensemble_attributes(inputs, frames), summary);
  }

 protected:
  /// Checks what a file must hold (require_frames, require_velocities) before its frames are
  /// selected, so that an empty file is named as such rather than as a bad --frames.
  virtual void require(const TrajectoryInput& input) const = 0;
  /// One file's compute object over `frames`.
  virtual Compute accumulate(const TrajectoryInput& input,
                             std::span<const std::size_t> frames) const = 0;
  /// The tables of `compute`, named like `first`'s, with `attributes` (source and frames).
  virtual std::vector<formats::ResultTable> tables(const Compute& compute,
                                                   const TrajectoryInput& first,
                                                   const formats::Parameters& attributes,
                                                   std::ostream& summary) const = 0;

  [[nodiscard]] formats::Parameters ensemble_attributes(
      const std::vector<TrajectoryInput>& inputs,
      const std::vector<std::vector<std::size_t>>& frames) const;

  FrameSelection frames_;
};

/// The source attributes of the seeds `inputs` of one state: the first seed's, with
/// source_file the seeds' files separated by spaces and seeds their number.
[[nodiscard]] formats::Parameters seeds_attributes(std::span<const TrajectoryInput> inputs);

/// The source attributes of an ensemble: seeds_attributes, with frame_attributes of the first
/// seed and frames_used summed over the seeds.
[[nodiscard]] formats::Parameters ensemble_source_attributes(
    const std::vector<TrajectoryInput>& inputs, const FrameSelection& selection,
    const std::vector<std::vector<std::size_t>>& frames);

template <class Compute>
formats::Parameters ComputeAnalysis<Compute>::ensemble_attributes(
    const std::vector<TrajectoryInput>& inputs,
    const std::vector<std::vector<std::size_t>>& frames) const {
  return ensemble_source_attributes(inputs, frames_, frames);
}

/// What the pass writes where.
struct PassConfig {
  std::string kind;                           ///< /gran_result kind, e.g. "corr"
  std::vector<std::filesystem::path> inputs;  ///< at least one
  std::filesystem::path output;               ///< .h5 or .csv, checked before any file is read
  std::string command_line;                   ///< the effective invocation (provenance)
  /// --ensemble: group the inputs by state_parameters, one set of tables per state, run<k>
  /// for the k-th state in order of its first file.
  bool ensemble = false;
  formats::ProgressOptions progress;  ///< --progress / --quiet, given to every input
};

/// The PassConfig of an analysis's config (its inputs, output, command_line, ensemble and
/// progress).
template <class Config>
[[nodiscard]] PassConfig pass_of(std::string kind, const Config& config) {
  return {std::move(kind),     config.inputs,   config.output,
          config.command_line, config.ensemble, config.progress};
}

/// The inputs grouped by state: indices into `inputs`, each group in command-line order, the
/// groups in order of their first file. Throws formats::FormatError for a file without
/// stored parameters.
[[nodiscard]] std::vector<std::vector<std::size_t>> group_by_state(
    const std::vector<std::filesystem::path>& inputs);

/// Every input through `analysis`, in order, into one result set with the provenance (nothing
/// written). Throws std::invalid_argument without inputs.
[[nodiscard]] formats::ResultSet analyze_files(const FileAnalysis& analysis, const PassConfig& pass,
                                               std::ostream& summary);

/// Checks pass.output (before any file is read), analyze_files, writes pass.output and says so
/// on `summary`.
void run_pass(const FileAnalysis& analysis, const PassConfig& pass, std::ostream& summary);

}  // namespace gran::analysis
