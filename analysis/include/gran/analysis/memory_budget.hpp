#pragma once
// The memory an analysis may allocate, checked before the work starts: a grid or a table
// too big for this process is refused with the option that sized it, the memory it would need
// and the limit, instead of std::bad_alloc (or the kernel's OOM killer) part-way through.

#include <string>

namespace gran::analysis {

struct MemoryBudget {
  double bytes = 0.0;  ///< what this process may still allocate
  std::string limit;   ///< which limit that is, e.g. "ulimit -v" or "MemAvailable"
};

/// The smallest of: the address-space limit (ulimit -v) less what the process already maps,
/// the cgroup's memory.max less its use (a SLURM job's memory), and MemAvailable.
MemoryBudget memory_budget();

/// Throws std::invalid_argument naming `option` if `bytes` exceeds the budget: "OPTION: WHAT
/// needs 3.2 GB, more than the 1.9 GB this process may allocate (ulimit -v); ADVICE".
void require_memory(double bytes, const std::string& option, const std::string& what,
                    const std::string& advice);

/// 1.23 GB, 456 MB, ... (decimal units).
std::string byte_text(double bytes);

}  // namespace gran::analysis
