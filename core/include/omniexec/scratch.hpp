// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Scratch memory for third-party code that allocates short-lived
// temporaries on the real-time path.
//
// A plugin's step()/advance() must not allocate (docs/plugins.md). Some
// libraries do it anyway, inside calls the plugin cannot avoid: Simbody 3.7
// builds a temporary SimTK::Vector in every realisation of the
// accelerations. A ScratchScope on the stack routes every `operator new` of
// the calling thread to a ScratchArena, preallocated (and touched) in
// configure(): a bump allocation, O(1), no lock, no system call, no page
// fault. `operator delete` of arena memory only counts the block as freed
// (from any thread). When the scope ends and every block taken in it has
// been freed, the arena starts again from its beginning; a block still
// alive then keeps the arena from rewinding until it is freed, so memory
// still in use is never handed out twice.
//
//   configure():  arena_ = std::make_unique<omniexec::ScratchArena>(64 * 1024);
//   advance():    omniexec::ScratchScope scratch(*arena_);
//                 library_call_that_allocates();
//
// What the arena cannot serve (it is full, or an alignment above 64 bytes)
// goes to the heap as usual and is counted (ScratchArena::Stats::overflows),
// and the executive counts every heap allocation on the tick thread in
// summary.json ("tick_heap_allocations"), so a too-small arena shows.
// Only C++ `operator new`/`delete` are routed: memory from malloc() is not.
//
// The routing lives in libomniexec's replacement of the global operator
// new/delete: it is active in every program that links libomniexec (the
// omniexec tools, the tests, hosts built on the SDK) and does not replace
// the program's own operator new, if it has one. AddressSanitizer's runtime
// defines operator new itself and takes precedence, so in ASan builds
// libomniexec does not replace it at all: the arena is bypassed and the
// library's temporaries come from the heap.
#pragma once

#include <cstddef>
#include <cstdint>

namespace omniexec {

class ScratchArena {
 public:
  /// Non-real-time. Reserves `bytes` (rounded up to 64) and touches every
  /// page, so no page fault is left for the real-time path. Throws
  /// std::bad_alloc, or std::invalid_argument for 0 bytes or when 16 arenas
  /// already exist in the process.
  explicit ScratchArena(std::size_t bytes);
  /// Non-real-time. Must not be in an open ScratchScope. Blocks still alive
  /// stay valid: the memory is released with the last of them.
  ~ScratchArena();
  ScratchArena(const ScratchArena&) = delete;
  ScratchArena& operator=(const ScratchArena&) = delete;

  struct Stats {
    std::uint64_t allocations = 0;  ///< blocks served from the arena
    std::uint64_t overflows = 0;    ///< requests in a scope that went to the heap
    std::uint64_t rewinds = 0;      ///< scope ends that restarted the arena
    std::uint64_t held_scopes = 0;  ///< scope ends that could not (a block still alive)
    std::size_t high_water = 0;     ///< bytes in use at most (block sizes rounded up)
    std::size_t capacity = 0;       ///< bytes
    std::size_t live_blocks = 0;    ///< blocks taken and not yet freed
  };
  /// Any thread; a consistent view only while no scope of this arena is open.
  Stats stats() const noexcept;

  /// True when p lies in some live arena of the process (any thread).
  static bool owns_any(const void* p) noexcept;

 private:
  friend class ScratchScope;
  friend void* scratch_take(std::size_t, std::size_t) noexcept;
  friend bool scratch_give_back(void*) noexcept;
  void* take(std::size_t bytes, std::size_t align) noexcept;
  void end_scope() noexcept;

  unsigned char* begin_ = nullptr;
  unsigned char* end_ = nullptr;
  unsigned char* top_ = nullptr;  // owner thread only, inside a scope
  std::uint64_t allocations_ = 0;
  std::uint64_t overflows_ = 0;
  std::uint64_t rewinds_ = 0;
  std::uint64_t held_scopes_ = 0;
  std::size_t high_water_ = 0;
  int slot_ = -1;

  void note_overflow() noexcept { ++overflows_; }
};

/// Real-time. Routes this thread's operator new to `arena` until it is
/// destroyed; scopes nest (the inner one wins, the outer one is restored).
/// One arena is in at most one open scope at a time.
class ScratchScope {
 public:
  explicit ScratchScope(ScratchArena& arena) noexcept;
  ~ScratchScope() noexcept;
  ScratchScope(const ScratchScope&) = delete;
  ScratchScope& operator=(const ScratchScope&) = delete;

 private:
  ScratchArena* arena_;
  ScratchArena* previous_;
};

/// Allocation counts of the calling thread since it started, by the
/// replacement operator new: blocks from the heap and from scratch arenas.
/// Real-time (two thread-local reads).
struct ThreadAllocationCounts {
  std::uint64_t heap = 0;
  std::uint64_t scratch = 0;
};
ThreadAllocationCounts thread_allocation_counts() noexcept;

/// For a program that replaces operator new itself (the allocation-counting
/// tests do) and wants the scratch routing too: call scratch_take() first
/// and use its block when not null; call scratch_give_back() first in
/// operator delete and stop when it returns true.
void* scratch_take(std::size_t bytes, std::size_t align) noexcept;
bool scratch_give_back(void* p) noexcept;

}  // namespace omniexec
