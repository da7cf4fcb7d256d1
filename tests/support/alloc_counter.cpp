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

void* operator new(std::size_t n) {
  if (void* p = from_scratch(n, __STDCPP_DEFAULT_NEW_ALIGNMENT__)) return p;
  note_allocation();
  if (void* p = raw_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return ::operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  if (void* p = from_scratch(n, __STDCPP_DEFAULT_NEW_ALIGNMENT__)) return p;
  note_allocation();
  return raw_malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return ::operator new(n, t); }
void* operator new(std::size_t n, std::align_val_t a) {
  if (void* p = from_scratch(n, static_cast<std::size_t>(a))) return p;
  note_allocation();
  void* p = nullptr;
  if (posix_memalign(&p, static_cast<std::size_t>(a), n ? n : 1) != 0) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t n, std::align_val_t a) { return ::operator new(n, a); }
void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, std::size_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t) noexcept { release(p); }
void operator delete(void* p, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { release(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { release(p); }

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

