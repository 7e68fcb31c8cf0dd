// gran-analyze structure on the shared trajectory pass: per file, StructureFactor over the
// selected frames, its result as one table.

#include "gran/analysis/structure_run.hpp"

#include <cstdio>
#include <limits>
#include <memory>
#include <ostream>
#include <stdexcept>

#include "gran/analysis/block_average.hpp"
#include "gran/analysis/structure_factor_table.hpp"
#include "gran/analysis/trajectory_pass.hpp"
#include "gran/formats/progress.hpp"

namespace gran::analysis {
namespace {

class StructureAnalysis final : public ComputeAnalysis<StructureFactor> {
 public:
  explicit StructureAnalysis(const StructureConfig& config)
      : ComputeAnalysis(config.frames), config_(config) {
    if (config.blocks < 1) throw std::invalid_argument("--blocks: expected at least 1, found 0");
    // Bad --dk / --kmax fail before any file is read.
    (void)StructureFactor(sf_config(Eigen::Vector2d(1.0, 1.0)));
  }

 protected:
  void require(const TrajectoryInput& input) const override {
    input.require_frames(1);
    input.require_velocities("(structure transforms them)");
  }

  StructureFactor start(const TrajectoryInput& input,
                        std::size_t /*inner_threads*/) const override {
    StructureFactor sf(sf_config(input.info().first_box));
    // A direct sum over many wave vectors can take minutes per frame: its progress within the
    // frame, besides the pass's frame by frame (one frame at a time: the first thread's).
    if (input.progress().enabled) {
      auto meter = std::make_shared<formats::ProgressMeter>(input.progress(), input.file() + ": ");
      auto frame_start = std::make_shared<double>(0.0);
      sf.report_particles([meter, frame_start](std::size_t done, std::size_t total) {
        if (done == 0) *frame_start = meter->elapsed_seconds();
        if (done > 0 && meter->due()) {
          meter->show("direct sum: " +
                      formats::count_progress("particle", done, total,
                                              meter->elapsed_seconds() - *frame_start));
        }
      });
    }
    return sf;
  }

  void add(StructureFactor& sf, const TrajectoryInput& /*input*/, std::size_t frame,
           FrameCache& cache) const override {
    sf.accumulate(cache.get(frame));
  }

  std::vector<formats::ResultTable> tables(const StructureFactor& sf, const TrajectoryInput& first,
                                           const formats::Parameters& attributes,
                                           std::ostream& summary) const override {
    formats::ResultTable table = structure_factor_table(sf, config_.blocks);
    table.name = first.table_name("structure");
    formats::Parameters merged = attributes;
    merged.merge(table.attributes);
    table.attributes = std::move(merged);
    print_summary(first, sf, summary);
    return {std::move(table)};
  }

 private:
  StructureFactorConfig sf_config(const Eigen::Vector2d& box) const {
    StructureFactorConfig c;
    c.dk = config_.dk.value_or(default_dk(box));
    c.k_max = config_.k_max;
    c.method = config_.method;
    c.lab_frame = config_.lab_frame;
    return c;
  }

  /// The first bin with wave vectors: S/T there, where a driven gas departs most from 1.
  void print_summary(const TrajectoryInput& input, const StructureFactor& sf,
                     std::ostream& summary) const {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    const StructureFactorResult r = sf.result(1);
    std::size_t first = 0;
    while (first < r.k.size() && !(r.wave_vectors[first] > 0.0)) ++first;
    const bool any = first < r.k.size();
    char line[512];
    std::snprintf(
        line, sizeof line,
        "%s: N = %zu, L = %.4g, %zu seed(s), %zu frame(s), method %s, T = %.4g; s_par/T = %.4g, "
        "s_perp/T = %.4g at k = %.3g\n",
        input.file().c_str(), input.info().particle_count, input.info().first_box.x(),
        sf.series().size(), r.frames, sf.method_used().c_str(), r.temperature.mean,
        any ? r.s_par_over_T[first].mean : nan, any ? r.s_perp_over_T[first].mean : nan,
        any ? r.k[first] : nan);
    summary << line << blocks_note(config_.blocks, sf.result(config_.blocks).blocks);
  }

  const StructureConfig& config_;
};

}  // namespace

void run_structure(const StructureConfig& config, std::ostream& summary) {
  run_pass(StructureAnalysis(config), pass_of("structure", config), summary);
}

formats::ResultSet structure_results(const StructureConfig& config, std::ostream& summary) {
  return analyze_files(StructureAnalysis(config), pass_of("structure", config), summary);
}

}  // namespace gran::analysis
