#include "gran/analysis/memory_budget.hpp"

#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace gran::analysis {
namespace {

/// The value of `key` (e.g. "VmSize:") in a /proc file of "key value kB" lines, in bytes.
double proc_kib(const char* file, const std::string& key) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) {
      std::istringstream fields(line.substr(key.size()));
      double kib = -1.0;
      fields >> kib;
      return kib >= 0.0 ? kib * 1024.0 : -1.0;
    }
  }
  return -1.0;
}

/// A number of bytes from a cgroup v2 file, or -1 ("max" or absent).
double cgroup_bytes(const std::string& file) {
  std::ifstream in(file);
  std::string text;
  if (!(in >> text) || text == "max") return -1.0;
  try {
    return std::stod(text);
  } catch (const std::exception&) {
    return -1.0;
  }
}

/// This process's cgroup v2 directory under /sys/fs/cgroup, or "" if none.
std::string cgroup_dir() {
  std::ifstream in("/proc/self/cgroup");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("0::", 0) == 0) return "/sys/fs/cgroup" + line.substr(3);
  }
  return {};
}

}  // namespace

MemoryBudget memory_budget() {
  MemoryBudget budget{HUGE_VAL, "no limit"};
  const auto consider = [&budget](double bytes, const char* limit) {
    if (bytes >= 0.0 && bytes < budget.bytes) budget = {bytes, limit};
  };
  rlimit as{};
  if (getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY) {
    const double mapped = proc_kib("/proc/self/status", "VmSize:");
    consider(static_cast<double>(as.rlim_cur) - std::max(0.0, mapped), "ulimit -v");
  }
  if (const std::string dir = cgroup_dir(); !dir.empty()) {
    const double max = cgroup_bytes(dir + "/memory.max");
    const double current = cgroup_bytes(dir + "/memory.current");
    if (max >= 0.0) consider(max - std::max(0.0, current), "the cgroup's memory.max");
  }
  consider(proc_kib("/proc/meminfo", "MemAvailable:"), "MemAvailable in /proc/meminfo");
  return budget;
}

std::string byte_text(double bytes) {
  const char* units[] = {"bytes", "kB", "MB", "GB", "TB", "PB"};
  int unit = 0;
  while (bytes >= 1000.0 && unit < 5) {
    bytes /= 1000.0;
    ++unit;
  }
  char text[64];
  std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.3g %s", bytes, units[unit]);
  return text;
}

void require_memory(double bytes, const std::string& option, const std::string& what,
                    const std::string& advice) {
  const MemoryBudget budget = memory_budget();
  if (!(bytes <= budget.bytes)) {  // NaN or overflowed estimates are refused too
    throw std::invalid_argument(option + ": " + what + " needs " + byte_text(bytes) +
                                ", more than the " + byte_text(std::max(0.0, budget.bytes)) +
                                " this process may allocate (" + budget.limit + "); " + advice);
  }
}

}  // namespace gran::analysis
