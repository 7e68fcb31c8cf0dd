// gran-sim runs with the accelerated bath: the driver's frame loop over Engine<Accelerated>
// (instantiated in engine_accelerated.cpp).
#include "accelerated_driver.hpp"
#include "gran/sim/accelerated_motion.hpp"

namespace gran::sim::driver {

RunSummary run_fresh_accelerated(const RunPlan& plan, const RunControl& control) {
  return run_fresh<Accelerated>(plan, control);
}

RunSummary run_resumed_accelerated(const RunPlan& plan, const RunControl& control) {
  return run_resumed<Accelerated>(plan, control);
}

TrialMeasurement timed_trial_accelerated(const RunPlan& plan, double budget_seconds) {
  return timed_trial<Accelerated>(plan, budget_seconds);
}

}  // namespace gran::sim::driver
