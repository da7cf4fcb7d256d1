// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Timing accounting: log-binned histograms of durations in ns, preallocated
// (a fixed array), so record() costs a few instructions and never allocates.
#pragma once

#include <array>
#include <cstdint>
#include <ctime>

namespace omniexec {

/// Monotonic wall-clock time in ns (vDSO clock_gettime: no system call).
inline std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

/// Histogram of non-negative durations [ns]. Values below 32 ns have a bin
/// each; above, every power of two [2^o, 2^(o+1)) is split into 32 equal
/// linear bins (width 1.6 to 3.1 % of the value, about 2.2 % on average), up
/// to 2^43 ns (about 2.4 h); larger values land in the last bin. Count, sum,
/// min and max are exact; quantiles are bin upper edges (never below the
/// exact value, at most one bin width above it).
class Histogram {
 public:
  static constexpr int kSubBits = 5;
  static constexpr int kSubBins = 1 << kSubBits;
  static constexpr int kTopOctave = 43;
  static constexpr int kBins = kSubBins * (kTopOctave - kSubBits + 2);

  void record(std::int64_t ns) noexcept;
  void reset() noexcept;

  std::int64_t count() const noexcept { return count_; }
  double mean() const noexcept { return count_ ? static_cast<double>(sum_) / count_ : 0.0; }
  std::int64_t min() const noexcept { return count_ ? min_ : 0; }
  std::int64_t max() const noexcept { return max_; }
  /// Upper edge of the bin holding quantile q in [0, 1] (clamped to max).
  std::int64_t quantile(double q) const noexcept;

  /// Number of recorded values v with lo <= v < hi, to bin resolution.
  std::int64_t count_between(std::int64_t lo, std::int64_t hi) const noexcept;

  /// Number of recorded values in bin `bin` (0 outside [0, kBins)).
  std::int64_t bin_count(int bin) const noexcept;

  static int bin_of(std::int64_t ns) noexcept;
  static std::int64_t bin_upper(int bin) noexcept;

 private:
  std::array<std::int64_t, kBins> bins_{};
  std::int64_t count_ = 0;
  std::int64_t sum_ = 0;
  std::int64_t min_ = 0;
  std::int64_t max_ = 0;
};

}  // namespace omniexec
