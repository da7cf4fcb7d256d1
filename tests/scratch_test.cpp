// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// omniexec::ScratchArena / ScratchScope (omniexec/scratch.hpp) through
// libomniexec's own replacement of operator new/delete: this program does
// not replace them itself (no alloc_counter), so every `new` below goes
// through the code the omniexec tools run.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "omniexec/scratch.hpp"

namespace omniexec {
namespace {

// Under AddressSanitizer its runtime's operator new takes precedence over
// libomniexec's, so nothing is routed (omniexec/scratch.hpp says so).
#if defined(__SANITIZE_ADDRESS__)
#define SKIP_UNDER_ASAN() GTEST_SKIP() << "ASan's operator new replaces libomniexec's"
#else
#define SKIP_UNDER_ASAN() (void)0
#endif

// Escapes through a volatile global so the compiler keeps the new/delete.
int* volatile g_sink = nullptr;

int* make_int(int v) {
  g_sink = new int(v);
  return g_sink;
}

TEST(Scratch, ScopeServesNewFromTheArenaAndOnlyInside) {
  SKIP_UNDER_ASAN();
  ScratchArena arena(4096);
  int* outside = make_int(1);
  EXPECT_FALSE(ScratchArena::owns_any(outside));
  const ThreadAllocationCounts c0 = thread_allocation_counts();
  int* inside = nullptr;
  {
    ScratchScope scope(arena);
    inside = make_int(2);
    EXPECT_TRUE(ScratchArena::owns_any(inside));
    EXPECT_EQ(*inside, 2);
    delete inside;
  }
  const ThreadAllocationCounts c1 = thread_allocation_counts();
  EXPECT_EQ(c1.scratch - c0.scratch, 1u);
  EXPECT_EQ(c1.heap - c0.heap, 0u);
  delete outside;
  EXPECT_EQ(thread_allocation_counts().heap - c1.heap, 0u);  // delete is not counted
  int* after = make_int(3);
  EXPECT_FALSE(ScratchArena::owns_any(after));
  EXPECT_EQ(thread_allocation_counts().heap - c1.heap, 1u);
  delete after;
  const ScratchArena::Stats s = arena.stats();
  EXPECT_EQ(s.allocations, 1u);
  EXPECT_EQ(s.rewinds, 1u);
  EXPECT_EQ(s.live_blocks, 0u);
  EXPECT_EQ(s.capacity, 4096u);
}

TEST(Scratch, ArenaRewindsWhenEveryBlockIsFree) {
  SKIP_UNDER_ASAN();
  ScratchArena arena(1024);
  void* first = nullptr;
  for (int round = 0; round < 1000; ++round) {  // far more than 1024 bytes in all
    ScratchScope scope(arena);
    std::vector<double> v(10, 1.5);
    if (round == 0) first = v.data();
    EXPECT_EQ(v.data(), first) << "round " << round << " did not start from the beginning";
    EXPECT_DOUBLE_EQ(std::accumulate(v.begin(), v.end(), 0.0), 15.0);
  }
  const ScratchArena::Stats s = arena.stats();
  EXPECT_EQ(s.allocations, 1000u);
  EXPECT_EQ(s.rewinds, 1000u);
  EXPECT_EQ(s.overflows, 0u);
  EXPECT_EQ(s.high_water, 80u);
}

TEST(Scratch, BlockAliveAtScopeEndIsNeverHandedOutTwice) {
  SKIP_UNDER_ASAN();
  ScratchArena arena(1024);
  int* survivor = nullptr;
  {
    ScratchScope scope(arena);
    survivor = make_int(42);
  }
  EXPECT_EQ(arena.stats().held_scopes, 1u);
  EXPECT_EQ(arena.stats().live_blocks, 1u);
  {
    ScratchScope scope(arena);
    int* next = make_int(7);
    EXPECT_NE(next, survivor);
    EXPECT_EQ(*survivor, 42);
    delete next;
  }
  EXPECT_EQ(arena.stats().held_scopes, 2u);
  delete survivor;  // outside any scope: only counted as freed
  {
    ScratchScope scope(arena);
    delete make_int(8);
  }
  EXPECT_EQ(arena.stats().rewinds, 1u);
  EXPECT_EQ(arena.stats().live_blocks, 0u);
}

TEST(Scratch, WhatDoesNotFitGoesToTheHeapAndIsCounted) {
  SKIP_UNDER_ASAN();
  ScratchArena arena(256);
  const ThreadAllocationCounts c0 = thread_allocation_counts();
  {
    ScratchScope scope(arena);
    std::vector<char> big(4096, 'x');
    EXPECT_FALSE(ScratchArena::owns_any(big.data()));
    std::vector<char> small(100, 'y');
    EXPECT_TRUE(ScratchArena::owns_any(small.data()));
  }
  const ThreadAllocationCounts c1 = thread_allocation_counts();
  EXPECT_EQ(c1.heap - c0.heap, 1u);
  EXPECT_EQ(c1.scratch - c0.scratch, 1u);
  EXPECT_EQ(arena.stats().overflows, 1u);
  EXPECT_EQ(arena.stats().allocations, 1u);
}

TEST(Scratch, AlignmentUpTo64FromTheArenaLargerFromTheHeap) {
  SKIP_UNDER_ASAN();
  struct alignas(64) Line {
    double v[8];
  };
  struct alignas(128) Wide {
    double v[16];
  };
  ScratchArena arena(4096);
  ScratchScope scope(arena);
  {
    auto c = std::make_unique<char>('c');  // leaves the top unaligned for the next one
    auto line = std::make_unique<Line>();
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(line.get()) % 64, 0u);
    EXPECT_TRUE(ScratchArena::owns_any(line.get()));
    auto wide = std::make_unique<Wide>();
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(wide.get()) % 128, 0u);
    EXPECT_FALSE(ScratchArena::owns_any(wide.get()));
  }
  EXPECT_EQ(arena.stats().overflows, 1u);
}

TEST(Scratch, DeleteFromAnotherThreadIsCounted) {
  SKIP_UNDER_ASAN();
  ScratchArena arena(1024);
  int* p = nullptr;
  {
    ScratchScope scope(arena);
    p = make_int(5);
  }
  EXPECT_EQ(arena.stats().live_blocks, 1u);
  std::thread([p] {
    EXPECT_FALSE(ScratchArena::owns_any(make_int(6)));  // no scope on this thread
    delete g_sink;
    delete p;
  }).join();
  EXPECT_EQ(arena.stats().live_blocks, 0u);
}

TEST(Scratch, ScopesNestAndRestore) {
  SKIP_UNDER_ASAN();
  ScratchArena outer(1024), inner(1024);
  ScratchScope a(outer);
  int* x = make_int(1);
  {
    ScratchScope b(inner);
    int* y = make_int(2);
    EXPECT_EQ(inner.stats().allocations, 1u);
    delete y;
  }
  int* z = make_int(3);
  EXPECT_EQ(outer.stats().allocations, 2u);
  EXPECT_EQ(inner.stats().rewinds, 1u);
  delete x;
  delete z;
}

TEST(Scratch, BlocksOutliveTheirArena) {
  SKIP_UNDER_ASAN();
  auto arena = std::make_unique<ScratchArena>(1024);
  std::string* s = nullptr;
  {
    ScratchScope scope(*arena);
    s = new std::string(64, 'z');  // two blocks: the string and its buffer
  }
  arena.reset();  // the memory stays, the blocks still belong to a (retired) arena
  EXPECT_TRUE(ScratchArena::owns_any(s));
  EXPECT_EQ(*s, std::string(64, 'z'));
  delete s;  // frees the retired arena with its last block
  EXPECT_FALSE(ScratchArena::owns_any(s));
}

TEST(Scratch, RefusesZeroBytesAndTooManyArenas) {
  SKIP_UNDER_ASAN();
  EXPECT_THROW(ScratchArena(0), std::invalid_argument);
  std::vector<std::unique_ptr<ScratchArena>> many;
  try {
    for (int i = 0; i < 32; ++i) many.push_back(std::make_unique<ScratchArena>(64));
    FAIL() << "32 arenas were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("16 arenas"), std::string::npos) << e.what();
  }
  EXPECT_EQ(many.size(), 16u);
  many.clear();
  EXPECT_NO_THROW(ScratchArena(64));  // the slots are free again
}

}  // namespace
}  // namespace omniexec
