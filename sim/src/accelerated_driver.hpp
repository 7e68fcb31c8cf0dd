#pragma once
// The frame loop (driver.hpp) for parabolic flights, instantiated in
// simulation_accelerated.cpp so that simulation.cpp need not compile the accelerated engine.

#include "driver.hpp"

namespace gran::sim::driver {

RunSummary run_fresh_accelerated(const RunPlan& plan, const RunControl& control);
RunSummary run_resumed_accelerated(const RunPlan& plan, const RunControl& control);
TrialMeasurement timed_trial_accelerated(const RunPlan& plan, double budget_seconds);

}  // namespace gran::sim::driver
