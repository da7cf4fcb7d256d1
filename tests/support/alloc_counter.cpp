// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The counting global allocator of the allocation tests (alloc_counter.hpp):
// replaces operator new/delete and, outside sanitizer builds, malloc,
// calloc and realloc for the whole test program. Like libomniexec's own
// replacement (core/src/scratch.cpp), operator new serves a thread's open
// omniexec::ScratchScope from its arena first; those blocks are counted
// apart (g_scratch_allocations), as they do not come from the heap.
#include "alloc_counter.hpp"

#include "omniexec/scratch.hpp"

#include <cstdlib>
#include <new>

// operator delete below frees what the replaced operator new took from malloc.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace omniexec::test {
thread_local bool t_counting = false;
std::atomic<long> g_allocations{0};
std::atomic<long> g_scratch_allocations{0};
}  // namespace omniexec::test

namespace {
void note_allocation() {
  if (omniexec::test::t_counting) omniexec::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#if !defined(__SANITIZE_ADDRESS__)
extern "C" void* __libc_malloc(std::size_t);
static void* raw_malloc(std::size_t n) { return __libc_malloc(n); }
#else
static void* raw_malloc(std::size_t n) { return std::malloc(n); }
#endif

namespace {
void* from_scratch(std::size_t n, std::size_t align) {
  void* p = omniexec::scratch_take(n, align);
  if (p != nullptr && omniexec::test::t_counting) {
    omniexec::test::g_scratch_allocations.fetch_add(1, std::memory_order_relaxed);
  }
  return p;
}
void release(void* p) {
  if (!omniexec::scratch_give_back(p)) std::free(p);
}
}  // namespace

namespace {
void* replacement_allocate(std::size_t n, std::size_t align) {
  if (void* p = from_scratch(n, align)) return p;
  note_allocation();
  void* p = nullptr;
  if (align <= __STDCPP_DEFAULT_NEW_ALIGNMENT__) {
    p = raw_malloc(n ? n : 1);
  } else if (posix_memalign(&p, align, n ? n : 1) != 0) {
    p = nullptr;
  }
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void replacement_release(void* p) noexcept { release(p); }
}  // namespace

// Every form, as libomniexec replaces them (core/src/replace_operator_new.inc).
#include "replace_operator_new.inc"

#if !defined(__SANITIZE_ADDRESS__)
// C allocations too (CVODE and other C code call malloc directly). The
// sanitizer build has its own malloc; there only operator new is counted.
extern "C" {
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t n) {
  note_allocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
  note_allocation();
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) {
  note_allocation();
  return __libc_realloc(p, n);
}
}
#endif

