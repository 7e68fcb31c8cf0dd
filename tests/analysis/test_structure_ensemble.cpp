// structure --ensemble on real gran-sim runs: two seeds of one elastic state and one run of a
// driven state (GRAN_ENSEMBLE_DIR/{a1,a2,b}.h5, made by the structure_ensemble_* fixtures).

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "gran/analysis/structure_run.hpp"
#include "gran/analysis/trajectory_pass.hpp"
#include "result_lookup.hpp"

namespace gran::analysis {
namespace {

using gran::test_support::column;

const std::filesystem::path dir = GRAN_ENSEMBLE_DIR;

/// The result set of `files` with 3 blocks (nothing written).
formats::ResultSet structure_of(const std::vector<std::filesystem::path>& files, bool ensemble) {
  StructureConfig config;
  config.inputs = files;
  config.output = dir / "unused.h5";
  config.blocks = 3;
  config.ensemble = ensemble;
  std::ostringstream summary;
  return structure_results(config, summary);
}

StructureFactor accumulate(const std::filesystem::path& file, double dk) {
  StructureFactorConfig config;
  config.dk = dk;
  StructureFactor sf(config);
  const formats::TrajectoryReader reader(file);
  for (std::size_t f = 0; f < reader.info().frame_count; ++f) sf.accumulate(reader.read_frame(f));
  return sf;
}

TEST(StructureEnsemble, TwoSeedsOfOneStateGiveOneTableWithErrorsFromBlocksWithinEachSeed) {
  const formats::ResultSet r = structure_of({dir / "a1.h5", dir / "b.h5", dir / "a2.h5"}, true);
  ASSERT_EQ(r.tables.size(), 2u);  // two states
  const formats::ResultTable& a = r.tables[0];
  EXPECT_EQ(a.name, "run0/structure");
  EXPECT_EQ(r.tables[1].name, "run1/structure");
  EXPECT_EQ(std::get<std::int64_t>(a.attributes.at("seeds")), 2);
  EXPECT_EQ(std::get<std::int64_t>(r.tables[1].attributes.at("seeds")), 1);
  EXPECT_EQ(std::get<std::string>(a.attributes.at("source_file")),
            (dir / "a1.h5").string() + " " + (dir / "a2.h5").string());

  // Direct computation: the pooled average over both seeds' frames, and errors from 3 blocks
  // within each seed (6 block ratios), from the seeds' per-frame sums.
  const double dk = std::get<double>(a.attributes.at("dk"));
  const StructureFactor a1 = accumulate(dir / "a1.h5", dk);
  const StructureFactor a2 = accumulate(dir / "a2.h5", dk);
  const std::vector<double>& s_perp = column(a, "s_perp");
  const std::vector<double>& s_perp_error = column(a, "s_perp_error");
  for (std::size_t bin = 1; bin < 4; ++bin) {
    double s = 0.0, n = 0.0;
    std::vector<double> ratios;
    double s_blocks = 0.0, n_blocks = 0.0;
    for (const StructureFactor* seed : {&a1, &a2}) {
      const auto& frames = seed->per_frame();
      const std::size_t length = frames.size() / 3;
      for (std::size_t f = 0; f < frames.size(); ++f) {
        s += frames[f].perp[bin];
        n += frames[f].wave_vectors[bin];
      }
      for (std::size_t block = 0; block < 3; ++block) {
        double bs = 0.0, bn = 0.0;
        for (std::size_t f = block * length; f < (block + 1) * length; ++f) {
          bs += frames[f].perp[bin];
          bn += frames[f].wave_vectors[bin];
        }
        ratios.push_back(bs / bn);
        s_blocks += bs;
        n_blocks += bn;
      }
    }
    double sq = 0.0;
    for (double x : ratios) sq += (x - s_blocks / n_blocks) * (x - s_blocks / n_blocks);
    // Same sums in another order: 1e-10 relative.
    // The table leaves out the empty bin 0, so kernel bin b is its row b - 1.
    EXPECT_NEAR(s_perp[bin - 1], s / n, 1e-10 * s_perp[bin - 1]) << "bin " << bin;
    EXPECT_NEAR(s_perp_error[bin - 1], std::sqrt(sq / 30.0), 1e-10 * s_perp_error[bin - 1])
        << "bin " << bin;
  }
}

TEST(StructureEnsemble, OneFileEqualsThePlainResult) {
  const formats::ResultSet plain = structure_of({dir / "b.h5"}, false);
  const formats::ResultSet ensemble = structure_of({dir / "b.h5"}, true);
  ASSERT_EQ(plain.tables.size(), 1u);
  ASSERT_EQ(ensemble.tables.size(), 1u);
  EXPECT_EQ(plain.tables[0].name, ensemble.tables[0].name);
  for (std::size_t c = 0; c < plain.tables[0].columns.size(); ++c) {
    const auto& p = plain.tables[0].columns[c].values;
    const auto& e = ensemble.tables[0].columns[c].values;
    ASSERT_EQ(p.size(), e.size());
    for (std::size_t k = 0; k < p.size(); ++k) {
      EXPECT_TRUE(p[k] == e[k] || (std::isnan(p[k]) && std::isnan(e[k])))
          << plain.tables[0].columns[c].name << "[" << k << "]";
    }
  }
  EXPECT_EQ(std::get<std::int64_t>(ensemble.tables[0].attributes.at("seeds")), 1);
}

}  // namespace
}  // namespace gran::analysis
