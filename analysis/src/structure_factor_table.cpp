#include "gran/analysis/structure_factor_table.hpp"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace gran::analysis {
namespace {

std::vector<double> means(const std::vector<MeanError>& values) {
  std::vector<double> out;
  for (const MeanError& v : values) out.push_back(v.mean);
  return out;
}

std::vector<double> errors(const std::vector<MeanError>& values) {
  std::vector<double> out;
  for (const MeanError& v : values) out.push_back(v.error);
  return out;
}

}  // namespace

formats::ResultTable structure_factor_table(const StructureFactor& sf, std::size_t blocks) {
  const StructureFactorResult r = without_empty_bins(sf.result(blocks));
  blocks = r.blocks;
  const StructureFactorConfig& p = sf.params();
  const std::string v = p.lab_frame ? "lab-frame velocity" : "velocity relative to the frame mean";
  const std::string err = "standard error from " + std::to_string(blocks) +
                          " block(s) of consecutive frames (NaN below 2 blocks)";
  const auto column = [](std::string name, std::string unit, std::string meaning,
                         std::vector<double> values) {
    return formats::ResultColumn{std::move(name), std::move(unit), std::move(meaning),
                                 std::move(values)};
  };
  formats::ResultTable table;
  table.columns = {
      column("k", "1/sigma", "mean |k| of the bin's wave vectors", r.k),
      column("k_lower", "1/sigma", "bin lower edge (inclusive)", r.k_lower),
      column("k_upper", "1/sigma", "bin upper edge (exclusive)", r.k_upper),
      column("wave_vectors", "1", "wave vectors per frame in the bin, k and -k counted separately",
             r.wave_vectors),
      column("s_par", "v0^2", "(1/N) |sum_j (v_j . k^) exp(i k.r_j)|^2, bin mean, " + v,
             means(r.s_par)),
      column("s_par_error", "v0^2", "error of s_par: " + err, errors(r.s_par)),
      column("s_perp", "v0^2", "(1/N) |sum_j (v_j . p) exp(i k.r_j)|^2, p across k, bin mean, " + v,
             means(r.s_perp)),
      column("s_perp_error", "v0^2", "error of s_perp: " + err, errors(r.s_perp)),
      column("s_par_over_T", "1", "s_par with each frame's S divided by that frame's T",
             means(r.s_par_over_T)),
      column("s_par_over_T_error", "1", "error of s_par_over_T: " + err, errors(r.s_par_over_T)),
      column("s_perp_over_T", "1", "s_perp with each frame's S divided by that frame's T",
             means(r.s_perp_over_T)),
      column("s_perp_over_T_error", "1", "error of s_perp_over_T: " + err, errors(r.s_perp_over_T)),
  };
  table.attributes = {
      {"dk", p.dk},
      {"k_max", p.k_max},
      {"method", sf.method_used()},
      {"method_requested", to_string(p.method)},
      {"grid_x", static_cast<std::int64_t>(sf.grid_size().x())},
      {"grid_y", static_cast<std::int64_t>(sf.grid_size().y())},
      {"window_width", static_cast<std::int64_t>(p.window_width)},
      {"oversampling", p.oversampling},
      {"direct_up_to", p.direct_up_to},
      {"lab_frame", static_cast<std::int64_t>(p.lab_frame ? 1 : 0)},
      {"blocks", static_cast<std::int64_t>(blocks)},
      {"temperature", r.temperature.mean},
      {"temperature_error", r.temperature.error},
  };
  return table;
}

}  // namespace gran::analysis
