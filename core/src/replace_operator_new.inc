// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The replaceable forms of the global operator new and delete, all written
// in terms of two functions that the including file defines first:
//
//   void* replacement_allocate(std::size_t bytes, std::size_t align);  // never nullptr: throws std::bad_alloc
//   void replacement_release(void* p) noexcept;                         // p may be nullptr
//
// Included by libomniexec (core/src/scratch.cpp: scratch arenas and per-thread
// counts) and by the allocation tests' counting allocator
// (tests/support/alloc_counter.cpp), so that both replace the same, complete
// set of forms. Include it at namespace scope, once per program part.

void* operator new(std::size_t n) { return replacement_allocate(n, __STDCPP_DEFAULT_NEW_ALIGNMENT__); }
void* operator new[](std::size_t n) { return replacement_allocate(n, __STDCPP_DEFAULT_NEW_ALIGNMENT__); }
void* operator new(std::size_t n, std::align_val_t a) {
  const auto align = static_cast<std::size_t>(a);
  return replacement_allocate(n, align > __STDCPP_DEFAULT_NEW_ALIGNMENT__ ? align : __STDCPP_DEFAULT_NEW_ALIGNMENT__);
}
void* operator new[](std::size_t n, std::align_val_t a) { return ::operator new(n, a); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return ::operator new(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return ::operator new(n, t); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return ::operator new(n, a);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t& t) noexcept {
  return ::operator new(n, a, t);
}

void operator delete(void* p) noexcept { replacement_release(p); }
void operator delete[](void* p) noexcept { replacement_release(p); }
void operator delete(void* p, std::size_t) noexcept { replacement_release(p); }
void operator delete[](void* p, std::size_t) noexcept { replacement_release(p); }
void operator delete(void* p, std::align_val_t) noexcept { replacement_release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { replacement_release(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { replacement_release(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { replacement_release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { replacement_release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { replacement_release(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { replacement_release(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { replacement_release(p); }
