#pragma once
// The pass over trajectory files that every gran-analyze analysis shares: open and check each
// input, select its frames (the --frames text parsed once, before any file is read), read them
// in order with the file and the frame named in any error, give every table the same source
// attributes, write one result file with its provenance and say so. An analysis plugs in as a
// FileAnalysis; its calculation is a compute object (compute.hpp) that takes plain frames and
// never needs this pass.

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gran/analysis/compute.hpp"
#include "gran/analysis/frame_range.hpp"
#include "gran/analysis/pass_options.hpp"
#include "gran/formats/parameters.hpp"
#include "gran/formats/partial_result.hpp"
#include "gran/formats/progress.hpp"
#include "gran/formats/result_writer.hpp"
#include "gran/formats/trajectory_reader.hpp"

namespace gran::analysis {

/// One input file, opened; run() is its position among the inputs (tables run<k>/...),
/// progress() how the passes over its frames report (silent by default), threads() how many
/// worker threads they may use, and parts() the partial results (merge) that stand for its
/// frames.
class TrajectoryInput {
 public:
  /// Throws formats::FormatError if the file cannot be read.
  TrajectoryInput(const std::filesystem::path& path, std::size_t run,
                  const formats::ProgressOptions& progress = {}, std::size_t threads = 1);

  [[nodiscard]] const formats::TrajectoryReader& reader() const { return reader_; }
  [[nodiscard]] const formats::TrajectoryInfo& info() const { return reader_.info(); }
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] std::size_t run() const { return run_; }
  [[nodiscard]] const formats::ProgressOptions& progress() const { return progress_; }
  [[nodiscard]] std::size_t threads() const { return threads_; }
  /// "run<k>/<table>".
  [[nodiscard]] std::string table_name(const std::string& table) const;
  /// Serialises the reads of this file's worker threads (the HDF5 library is not thread-safe).
  [[nodiscard]] std::mutex& read_lock() const { return *read_lock_; }

  /// The parts' samples of this file (merge), in order of their first frame, each with the
  /// part file it came from; empty for a pass that reads frames.
  struct Part {
    std::string file;
    const formats::PartialInput* input;
  };
  [[nodiscard]] const std::vector<Part>& parts() const { return parts_; }
  void set_parts(std::vector<Part> parts) { parts_ = std::move(parts); }
  /// True when the pass writes a partial result of this file: checks that concern all of a
  /// merge's frames (e.g. how many there are) wait for the merge.
  [[nodiscard]] bool partial() const { return partial_; }
  void set_partial() { partial_ = true; }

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
  std::size_t threads_;
  std::unique_ptr<std::mutex> read_lock_ = std::make_unique<std::mutex>();
  std::vector<Part> parts_;
  bool partial_ = false;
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
                                                   const std::string& selection,
                                                   std::span<const std::size_t> frames);

/// Reads the frames of one file on demand and keeps those a later call may still need (a
/// lagged analysis reads frame f + lag while at origin f). Every read of the file holds the
/// input's read_lock(), so that worker threads each with their own cache may share the file.
class FrameCache {
 public:
  explicit FrameCache(const TrajectoryInput& input) : input_(input) {}
  const formats::Frame& get(std::size_t index);
  void forget_before(std::size_t index);
  /// f(reader) under the read lock, for reads other than frames (e.g. the collision log).
  template <class F>
  auto read(F&& f) const {
    const std::lock_guard lock(input_.read_lock());
    return f(input_.reader());
  }

 private:
  const TrajectoryInput& input_;
  std::map<std::size_t, formats::Frame> frames_;
};

/// Calls visit(piece, first, last, cache, tick) for the contiguous pieces [first, last) of
/// [0, count) (as many pieces as threads, at most one per sample), on `threads` threads, each
/// piece with its own cache. visit calls tick(n) as it completes n more of the `total` units
/// the progress line counts (`what`: "frame", "collision"), for a line as input.progress()
/// asks ("file: frame 40 of 100, 3.1 frames/s, ETA 19 s"). The exception of the first piece
/// that failed is rethrown once all have stopped. Returns the number of pieces.
std::size_t for_each_piece(
    const TrajectoryInput& input, std::size_t count, std::size_t threads, const std::string& what,
    std::size_t total,
    const std::function<void(std::size_t piece, std::size_t first, std::size_t last,
                             FrameCache& cache, const std::function<void(std::size_t)>& tick)>&
        visit);

/// The number of worker threads the process may run: the CPUs of its affinity mask (a SLURM
/// allocation or taskset), at least 1.
[[nodiscard]] std::size_t available_threads();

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
  /// The samples `input` contributes, not yet reduced to tables (--partial). Throws
  /// std::invalid_argument naming --partial unless the analysis supports partial results.
  virtual formats::PartialInput partial(const TrajectoryInput& input) const;
};

/// Merging (TrajectoryInput::parts()): the parts' frames of `input`, one after the other;
/// throws std::invalid_argument naming two parts whose frames overlap or are out of order, or
/// a part whose frames the file no longer holds as they were.
[[nodiscard]] std::vector<std::size_t> merged_frames(const TrajectoryInput& input);
/// The state of `input`'s k-th part.
[[nodiscard]] ComputeState part_state(const TrajectoryInput& input, std::size_t k);
/// The parts' frames as a selection: start:stop:step if they are equally spaced, else the
/// parts' own selections joined by " + ".
[[nodiscard]] std::string merged_selection_text(const TrajectoryInput& input,
                                                std::span<const std::size_t> frames);

/// An analysis whose calculation is one compute object (compute.hpp) per file: the pass reads
/// the selected frames into it, on input.threads() threads, each accumulating a contiguous
/// piece of the frames into its own object, joined in frame order (Series::continued), so
/// that the result has the same bits for any number of threads. For an ensemble it appends
/// the seeds' objects, one series each, so that the errors come from blocks within each seed.
/// With --partial the objects' samples are written instead of tables; a merge restores them
/// from the parts in place of reading frames.
template <ComputeObject Compute>
class ComputeAnalysis : public FileAnalysis {
 public:
  explicit ComputeAnalysis(const std::string& frames) : frames_(frames) {}

  std::vector<formats::ResultTable> analyze(const TrajectoryInput& input,
                                            std::ostream& summary) const override {
    require(input);
    const std::vector<std::size_t> frames = selected(input);
    const Compute compute = collect(input, frames);
    formats::Parameters attributes = input.source_attributes();
    attributes.merge(frame_attributes(input, selection_text(input, frames), frames));
    return tables(compute, input, attributes, summary);
  }

  std::vector<formats::ResultTable> analyze_ensemble(const std::vector<TrajectoryInput>& inputs,
                                                     std::ostream& summary) const override {
    std::vector<std::vector<std::size_t>> frames;
    for (const auto& input : inputs) {
      require(input);
      frames.push_back(selected(input));
    }
    Compute ensemble = collect(inputs.front(), frames.front());
    for (std::size_t k = 1; k < inputs.size(); ++k) ensemble.append(collect(inputs[k], frames[k]));
    const formats::Parameters attributes =
        ensemble_source_attributes(inputs, selection_text(inputs.front(), frames.front()), frames);
    return tables(ensemble, inputs.front(), attributes, summary);
  }

  formats::PartialInput partial(const TrajectoryInput& input) const override {
    require(input);
    const std::vector<std::size_t> frames = selected(input);
    ComputeState state = collect(input, frames).state();
    formats::PartialInput part;
    part.source_file = input.file();
    part.source_frames = static_cast<std::int64_t>(input.info().frame_count);
    part.samples.assign(frames.begin(), frames.end());
    part.series = std::move(state.series);
    part.arrays = std::move(state.arrays);
    part.attributes = std::move(state.attributes);
    part.attributes["frame_selection"] = selection_text(input, frames);
    return part;
  }

 protected:
  /// Checks what a file must hold (require_frames, require_velocities) before its frames are
  /// selected, so that an empty file is named as such rather than as a bad --frames.
  virtual void require(const TrajectoryInput& input) const = 0;
  /// A fresh compute object for `input`'s frames; `inner_threads` (>= 1) threads it may use
  /// within one sample, when there are fewer samples than threads.
  virtual Compute start(const TrajectoryInput& input, std::size_t inner_threads) const = 0;
  /// Adds frame `frame` of `input` to `compute`, reading through `cache`.
  virtual void add(Compute& compute, const TrajectoryInput& input, std::size_t frame,
                   FrameCache& cache) const = 0;
  /// The tables of `compute`, named like `first`'s, with `attributes` (source and frames).
  virtual std::vector<formats::ResultTable> tables(const Compute& compute,
                                                   const TrajectoryInput& first,
                                                   const formats::Parameters& attributes,
                                                   std::ostream& summary) const = 0;

  /// The selection as stored in the tables: --frames's, or the parts' frames as one when
  /// merging.
  [[nodiscard]] std::string selection_text(const TrajectoryInput& input,
                                           std::span<const std::size_t> frames) const {
    return input.parts().empty() ? frames_.text(input) : merged_selection_text(input, frames);
  }

  /// The frames of `input`: those of --frames, or of its parts when merging.
  [[nodiscard]] std::vector<std::size_t> selected(const TrajectoryInput& input) const {
    if (input.parts().empty()) return frames_.indices(input);
    return merged_frames(input);
  }

  /// One file's compute object over `frames`: read on input.threads() threads, or restored
  /// from its parts.
  [[nodiscard]] Compute collect(const TrajectoryInput& input,
                                std::span<const std::size_t> frames) const {
    if (!input.parts().empty()) {
      Compute all = start(input, 1);
      for (std::size_t k = 0; k < input.parts().size(); ++k) {
        Compute piece = start(input, 1);
        piece.restore(part_state(input, k));
        all.append(piece, Series::continued);
      }
      return all;
    }
    const std::size_t outer = std::max<std::size_t>(1, std::min(input.threads(), frames.size()));
    const std::size_t inner = std::max<std::size_t>(1, input.threads() / outer);
    std::vector<std::optional<Compute>> pieces(outer);
    const std::size_t used =
        for_each_piece(input, frames.size(), outer, "frame", frames.size(),
                       [&](std::size_t piece, std::size_t first, std::size_t last,
                           FrameCache& cache, const std::function<void(std::size_t)>& tick) {
                         Compute compute = start(input, inner);
                         for (std::size_t k = first; k < last; ++k) {
                           const std::size_t f = frames[k];
                           try {
                             add(compute, input, f, cache);
                           } catch (const std::invalid_argument& e) {
                             throw std::invalid_argument(input.file() + ": frame " +
                                                         std::to_string(f) + ": " + e.what());
                           }
                           cache.forget_before(f + 1);
                           tick(1);
                         }
                         pieces[piece].emplace(std::move(compute));
                       });
    Compute all = std::move(*pieces.front());
    for (std::size_t p = 1; p < used; ++p) all.append(*pieces[p], Series::continued);
    return all;
  }

  FrameSelection frames_;
};

/// The source attributes of the seeds `inputs` of one state: the first seed's, with
/// source_file the seeds' files separated by spaces and seeds their number.
[[nodiscard]] formats::Parameters seeds_attributes(std::span<const TrajectoryInput> inputs);

/// The source attributes of an ensemble: seeds_attributes, with frame_attributes of the first
/// seed and frames_used summed over the seeds.
[[nodiscard]] formats::Parameters ensemble_source_attributes(
    const std::vector<TrajectoryInput>& inputs, const std::string& selection,
    const std::vector<std::vector<std::size_t>>& frames);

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
  PassOptions pass;                   ///< threads, --partial, merge
};

/// The PassConfig of an analysis's config (its inputs, output, command_line, ensemble,
/// progress and pass).
template <class Config>
[[nodiscard]] PassConfig pass_of(std::string kind, const Config& config) {
  return {std::move(kind), config.inputs,   config.output, config.command_line,
          config.ensemble, config.progress, config.pass};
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

/// The partial result of every input through `analysis` (nothing written): their samples,
/// not yet reduced to tables. Throws std::invalid_argument without inputs.
[[nodiscard]] formats::PartialResult partial_of(const FileAnalysis& analysis,
                                                const PassConfig& pass);

/// Checks pass.output (before any file is read), analyze_files (or partial_of with
/// pass.pass.partial), writes pass.output and says so on `summary`.
void run_pass(const FileAnalysis& analysis, const PassConfig& pass, std::ostream& summary);

}  // namespace gran::analysis
