// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Scratch arenas (omniexec/scratch.hpp) and libomniexec's replacement of the
// global operator new/delete that routes a thread's allocations to the arena
// of its open ScratchScope and counts every thread's allocations.
//
// The replacement keeps the standard library's behaviour outside a scope:
// memory from malloc (aligned_alloc for the over-aligned forms), the
// new-handler loop, std::bad_alloc, free() in every operator delete. It can
// be called before this library's static initialisers have run (the dynamic
// linker binds every operator new of the process to it from the first
// call), so everything it touches is constant-initialised.
#include "omniexec/scratch.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>

// operator delete frees what the replaced operator new took from malloc.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace omniexec {
namespace {

constexpr int kMaxArenas = 16;
constexpr std::size_t kGranule = 16;    // every block's size is a multiple of it
constexpr std::size_t kMaxAlign = 64;   // larger alignments go to the heap
constexpr std::size_t kDefaultAlign = __STDCPP_DEFAULT_NEW_ALIGNMENT__;

// The registry of arenas, for operator delete's "is this block ours" from
// any thread: each slot holds an arena's address range and its count of
// live blocks. A slot outlives its arena while blocks taken from it are
// still alive (a "zombie": the memory is kept, and freed with the last
// block), so a late operator delete never hands arena memory to free().
struct Slot {
  std::atomic<std::uintptr_t> begin{0};
  std::atomic<std::uintptr_t> end{0};
  std::atomic<std::size_t> live{0};
  std::atomic<bool> zombie{false};
  std::atomic<bool> used{false};
};
constinit Slot g_slots[kMaxArenas];
constinit std::atomic<int> g_slots_used{0};
// The lowest and highest address of any arena: a fast reject for delete.
constinit std::atomic<std::uintptr_t> g_lo{~std::uintptr_t{0}};
constinit std::atomic<std::uintptr_t> g_hi{0};

Slot* slot_of(const void* p) noexcept {
  if (g_slots_used.load(std::memory_order_acquire) == 0) return nullptr;
  const auto a = reinterpret_cast<std::uintptr_t>(p);
  if (a < g_lo.load(std::memory_order_relaxed) || a >= g_hi.load(std::memory_order_relaxed)) {
    return nullptr;
  }
  for (Slot& slot : g_slots) {
    if (!slot.used.load(std::memory_order_acquire)) continue;
    if (a >= slot.begin.load(std::memory_order_relaxed) &&
        a < slot.end.load(std::memory_order_relaxed)) {
      return &slot;
    }
  }
  return nullptr;
}

void free_slot(Slot& slot) noexcept {
  std::free(reinterpret_cast<void*>(slot.begin.load(std::memory_order_relaxed)));
  slot.begin.store(0, std::memory_order_relaxed);
  slot.end.store(0, std::memory_order_relaxed);
  slot.zombie.store(false, std::memory_order_relaxed);
  slot.used.store(false, std::memory_order_release);
  g_slots_used.fetch_sub(1, std::memory_order_acq_rel);
}

// initial-exec: libomniexec is loaded with the program (never dlopen'ed), so
// its thread-locals sit in the static TLS block; no __tls_get_addr, which
// could itself allocate.
#define OMNIEXEC_TLS thread_local __attribute__((tls_model("initial-exec")))
constinit OMNIEXEC_TLS ScratchArena* t_scope = nullptr;
constinit OMNIEXEC_TLS std::uint64_t t_heap = 0;
constinit OMNIEXEC_TLS std::uint64_t t_scratch = 0;

[[maybe_unused]] void* heap_allocate(std::size_t n) {
  if (n == 0) n = 1;
  for (;;) {
    if (void* p = std::malloc(n)) return p;
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}

[[maybe_unused]] void* heap_allocate_aligned(std::size_t n, std::size_t align) {
  if (n == 0) n = 1;
  // aligned_alloc wants a size that is a multiple of the alignment.
  const std::size_t size = (n + align - 1) & ~(align - 1);
  if (size < n) throw std::bad_alloc();
  for (;;) {
    if (void* p = std::aligned_alloc(align, size)) return p;
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}

[[maybe_unused]] void* scratch_or_heap(std::size_t n, std::size_t align) {
  if (void* p = scratch_take(n, align)) return p;
  ++t_heap;
  return align <= kDefaultAlign ? heap_allocate(n) : heap_allocate_aligned(n, align);
}

[[maybe_unused]] void release(void* p) noexcept {
  if (p == nullptr) return;
  if (scratch_give_back(p)) return;
  std::free(p);
}

}  // namespace

ScratchArena::ScratchArena(std::size_t bytes) {
  if (bytes == 0) throw std::invalid_argument("ScratchArena: a capacity of 0 bytes");
  const std::size_t size = (bytes + kMaxAlign - 1) & ~(kMaxAlign - 1);
  begin_ = static_cast<unsigned char*>(std::aligned_alloc(kMaxAlign, size));
  if (begin_ == nullptr) throw std::bad_alloc();
  std::memset(begin_, 0, size);  // touch every page now, not on the real-time path
  end_ = begin_ + size;
  top_ = begin_;
  for (int i = 0; i < kMaxArenas; ++i) {
    bool expected = false;
    if (g_slots[i].used.compare_exchange_strong(expected, true, std::memory_order_acq_rel)) {
      slot_ = i;
      break;
    }
  }
  if (slot_ < 0) {
    std::free(begin_);
    throw std::invalid_argument("ScratchArena: 16 arenas exist already in this process");
  }
  const auto lo = reinterpret_cast<std::uintptr_t>(begin_);
  const auto hi = reinterpret_cast<std::uintptr_t>(end_);
  Slot& slot = g_slots[slot_];
  slot.live.store(0, std::memory_order_relaxed);
  slot.begin.store(lo, std::memory_order_relaxed);
  slot.end.store(hi, std::memory_order_relaxed);
  // Widen the fast-reject range (never narrowed: a stale range only costs
  // the registry walk).
  std::uintptr_t cur = g_lo.load(std::memory_order_relaxed);
  while (lo < cur && !g_lo.compare_exchange_weak(cur, lo, std::memory_order_relaxed)) {
  }
  cur = g_hi.load(std::memory_order_relaxed);
  while (hi > cur && !g_hi.compare_exchange_weak(cur, hi, std::memory_order_relaxed)) {
  }
  g_slots_used.fetch_add(1, std::memory_order_acq_rel);
}

ScratchArena::~ScratchArena() {
  Slot& slot = g_slots[slot_];
  slot.zombie.store(true, std::memory_order_release);
  // The last block's operator delete frees a zombie; this frees it when no
  // block is alive. The compare-exchange on zombie settles the race with a
  // concurrent last delete: exactly one of the two frees the memory.
  if (slot.live.load(std::memory_order_acquire) == 0) {
    bool expected = true;
    if (slot.zombie.compare_exchange_strong(expected, false, std::memory_order_acq_rel)) {
      free_slot(slot);
    }
  }
}

void* ScratchArena::take(std::size_t bytes, std::size_t align) noexcept {
  if (align > kMaxAlign) return nullptr;
  if (bytes == 0) bytes = 1;
  const std::size_t size = (bytes + kGranule - 1) & ~(kGranule - 1);
  if (size < bytes) return nullptr;
  const auto top = reinterpret_cast<std::uintptr_t>(top_);
  const std::uintptr_t start = (top + align - 1) & ~(static_cast<std::uintptr_t>(align) - 1);
  const auto end = reinterpret_cast<std::uintptr_t>(end_);
  if (start > end || end - start < size) return nullptr;
  top_ = reinterpret_cast<unsigned char*>(start + size);
  g_slots[slot_].live.fetch_add(1, std::memory_order_relaxed);
  ++allocations_;
  high_water_ = std::max(high_water_, static_cast<std::size_t>(top_ - begin_));
  return reinterpret_cast<void*>(start);
}

void ScratchArena::end_scope() noexcept {
  if (g_slots[slot_].live.load(std::memory_order_acquire) == 0) {
    top_ = begin_;
    ++rewinds_;
  } else {
    ++held_scopes_;
  }
}

ScratchArena::Stats ScratchArena::stats() const noexcept {
  Stats s;
  s.allocations = allocations_;
  s.overflows = overflows_;
  s.rewinds = rewinds_;
  s.held_scopes = held_scopes_;
  s.high_water = high_water_;
  s.capacity = static_cast<std::size_t>(end_ - begin_);
  s.live_blocks = g_slots[slot_].live.load(std::memory_order_acquire);
  return s;
}

bool ScratchArena::owns_any(const void* p) noexcept { return slot_of(p) != nullptr; }

ScratchScope::ScratchScope(ScratchArena& arena) noexcept : arena_(&arena), previous_(t_scope) {
  t_scope = arena_;
}

ScratchScope::~ScratchScope() noexcept {
  t_scope = previous_;
  arena_->end_scope();
}

ThreadAllocationCounts thread_allocation_counts() noexcept { return {t_heap, t_scratch}; }

void* scratch_take(std::size_t bytes, std::size_t align) noexcept {
  ScratchArena* arena = t_scope;
  if (arena == nullptr) return nullptr;
  void* p = arena->take(bytes, align);
  if (p == nullptr) {
    arena->note_overflow();
    return nullptr;
  }
  ++t_scratch;
  return p;
}

bool scratch_give_back(void* p) noexcept {
  Slot* slot = slot_of(p);
  if (slot == nullptr) return false;
  if (slot->live.fetch_sub(1, std::memory_order_acq_rel) == 1 &&
      slot->zombie.load(std::memory_order_acquire)) {
    bool expected = true;
    if (slot->zombie.compare_exchange_strong(expected, false, std::memory_order_acq_rel)) {
      free_slot(*slot);
    }
  }
  return true;
}

}  // namespace omniexec

// ---- the replacement global operator new / delete --------------------------
// Not in AddressSanitizer builds: its runtime defines operator new/delete
// itself and comes first in the lookup order, and a replacement here as well
// would bind some of libomniexec's own calls to one and some to the other
// (ASan reports the mix as an alloc-dealloc mismatch). There the scratch
// routing of the program's operator new is off (a program that replaces
// operator new itself and calls scratch_take(), as the allocation tests do,
// still routes) and Simbody's temporaries come
// from the heap, as omniexec/scratch.hpp says.
#if !defined(__SANITIZE_ADDRESS__)

namespace {
void* replacement_allocate(std::size_t n, std::size_t align) { return omniexec::scratch_or_heap(n, align); }
void replacement_release(void* p) noexcept { omniexec::release(p); }
}  // namespace

#include "replace_operator_new.inc"

#endif  // !__SANITIZE_ADDRESS__
