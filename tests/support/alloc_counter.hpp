// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Allocation counting for the tests that prove the real-time path does not
// allocate. A test program links the object library omniexec_alloc_counter
// (tests/support/alloc_counter.cpp), which replaces the global operator
// new/delete and malloc/calloc/realloc; allocations are counted only on a
// thread whose t_counting is true. (In sanitizer builds only operator new is
// counted: the sanitizer owns malloc.)
#pragma once

#include <atomic>

namespace omniexec::test {
extern thread_local bool t_counting;    ///< count allocations of this thread
extern std::atomic<long> g_allocations; ///< heap allocations counted so far
/// operator new calls of counting threads served by an omniexec::ScratchArena
extern std::atomic<long> g_scratch_allocations;

/// The heap allocations this thread makes while `f()` runs.
template <class F>
long allocations_during(F&& f) {
  const long before = g_allocations.load();
  t_counting = true;
  f();
  t_counting = false;
  return g_allocations.load() - before;
}
}  // namespace omniexec::test
