// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// A single-producer single-consumer triple buffer: the producer always has a
// slot of its own to write, the consumer always has a slot of its own to
// read, and the third slot ("middle") is exchanged between them with one
// atomic exchange. Both sides are wait-free (no retry loop, no lock, no
// allocation); the consumer gets the latest published value, older ones are
// overwritten (latest-value semantics, what a sensor hand-over wants). Each
// slot is owned by exactly one side at any time, so the payload is plain
// (no data race), and the exchange's acquire/release ordering publishes it.
#pragma once

#include <atomic>
#include <cstdint>
#include <type_traits>

namespace omniexec::realtime {

template <class T>
class TripleBuffer {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  TripleBuffer() = default;
  TripleBuffer(const TripleBuffer&) = delete;
  TripleBuffer& operator=(const TripleBuffer&) = delete;

  /// Producer: the slot to fill before publish().
  T& back() noexcept { return slots_[back_]; }
  /// Producer: hand the filled slot over; the producer gets the old middle.
  void publish() noexcept {
    const std::uint8_t old = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh),
                                              std::memory_order_acq_rel);
    back_ = old & kIndex;
  }

  /// Consumer: take the latest published slot, if one was published since
  /// the last call. Returns true when front() changed.
  bool update() noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = old & kIndex;
    return true;
  }
  /// Consumer: the slot taken by the last update() (value-initialised before).
  const T& front() const noexcept { return slots_[front_]; }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  static_assert(std::atomic<std::uint8_t>::is_always_lock_free);

  T slots_[3] = {};
  alignas(64) std::atomic<std::uint8_t> middle_{1};
  alignas(64) std::uint8_t back_ = 0;   // producer's
  alignas(64) std::uint8_t front_ = 2;  // consumer's
};

}  // namespace omniexec::realtime
