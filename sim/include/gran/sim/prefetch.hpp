#pragma once
// A software prefetch that the compiler cannot delete.
//
// GCC judges a function whose only effects are __builtin_prefetch calls to be pure, and a call
// to a pure function whose result is unused is dead code: it deletes the call, prefetches and
// all. An asm volatile statement is an effect of its own and stays wherever it is written.

namespace gran::sim {

/// Starts loading the cache line holding `p` into all cache levels (prefetcht0 on x86).
/// Never faults, whatever `p` points to.
inline void prefetch(const void* p) {
#if defined(__x86_64__) || defined(__i386__)
  asm volatile("prefetcht0 %0" : : "m"(*static_cast<const char*>(p)));
#else
  // Kept only where it is inlined into code with other effects; see above.
  __builtin_prefetch(p);
#endif
}

}  // namespace gran::sim
