// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// A bounded single-producer single-consumer ring of N trivially copyable
// values, preallocated (a member array): push() and pop() are wait-free (one
// acquire load and one release store each, no lock, no allocation, no
// retry). Unlike the triple buffer, nothing is overwritten: a full ring
// refuses the push (the caller counts it). For rare messages that must all
// arrive in order, e.g. a task's failsafe events on their way from step()
// to an I/O thread.
#pragma once

#include <atomic>
#include <cstddef>
#include <type_traits>

namespace omniexec::realtime {

template <class T, std::size_t N>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>);
  static_assert(N >= 2 && (N & (N - 1)) == 0, "N must be a power of two");

 public:
  SpscRing() = default;
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  /// Producer: false (and nothing stored) when the ring is full.
  bool push(const T& value) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) == N) return false;
    slots_[head & (N - 1)] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Consumer: false when the ring is empty.
  bool pop(T& out) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (head_.load(std::memory_order_acquire) == tail) return false;
    out = slots_[tail & (N - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

 private:
  T slots_[N] = {};
  alignas(64) std::atomic<std::size_t> head_{0};  // written by the producer
  alignas(64) std::atomic<std::size_t> tail_{0};  // written by the consumer
};

}  // namespace omniexec::realtime
