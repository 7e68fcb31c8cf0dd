#pragma once
// FFTW's planner is not thread-safe, its plans' execution is: every plan gran makes or
// destroys holds one lock, so that the pass's worker threads may each keep their own plans.

#include <fftw3.h>

#include <mutex>

namespace gran::analysis::detail {

inline std::mutex& fftw_planner_lock() {
  static std::mutex lock;
  return lock;
}

/// make() (which makes a plan) under the planner's lock.
template <class Make>
fftw_plan planned(Make make) {
  const std::lock_guard lock(fftw_planner_lock());
  return make();
}

inline void destroy_plan(fftw_plan plan) {
  const std::lock_guard lock(fftw_planner_lock());
  fftw_destroy_plan(plan);
}

}  // namespace gran::analysis::detail
