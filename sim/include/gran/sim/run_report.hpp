#pragma once
// What gran-sim tells its user about a run: the progress line while it runs and the line that
// says how it ended.

#include <string>

#include "gran/sim/simulation.hpp"

namespace gran::sim {

/// "frame 12/100, t = 11, 3.2e+06 collisions/s, ETA 40 s" (or the equilibration's).
std::string progress_line(const Progress& p);

/// How a run into `file` ended: nothing to do, an inelastic collapse ("error: ..."), a signal
/// (with how to continue), or done with its figures.
std::string outcome_line(const RunSummary& summary, const std::string& file);

/// Whether the run reached its stop (or had nothing to do): not collapsed, not interrupted.
bool finished(const RunSummary& summary);

}  // namespace gran::sim
