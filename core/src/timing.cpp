// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "timing.hpp"

#include <bit>
#include <cmath>

namespace omniexec {

int Histogram::bin_of(std::int64_t ns) noexcept {
  if (ns < kSubBins) return ns < 0 ? 0 : static_cast<int>(ns);
  const auto u = static_cast<std::uint64_t>(ns);
  const int octave = 63 - std::countl_zero(u);  // floor(log2), >= kSubBits
  // The kSubBins bins of octave o cover [2^o, 2^(o+1)) in equal linear steps.
  const int sub = static_cast<int>((u >> (octave - kSubBits)) & (kSubBins - 1));
  const int bin = (octave - kSubBits + 1) * kSubBins + sub;
  return bin < kBins ? bin : kBins - 1;
}

std::int64_t Histogram::bin_upper(int bin) noexcept {
  if (bin < kSubBins) return bin;
  const int octave = bin / kSubBins + kSubBits - 1;
  const int sub = bin % kSubBins;
  return ((static_cast<std::int64_t>(kSubBins + sub + 1)) << (octave - kSubBits)) - 1;
}

std::int64_t Histogram::bin_count(int bin) const noexcept {
  return bin >= 0 && bin < kBins ? bins_[static_cast<std::size_t>(bin)] : 0;
}

void Histogram::record(std::int64_t ns) noexcept {
  if (ns < 0) ns = 0;
  ++bins_[static_cast<std::size_t>(bin_of(ns))];
  if (count_ == 0 || ns < min_) min_ = ns;
  if (ns > max_) max_ = ns;
  ++count_;
  sum_ += ns;
}

std::int64_t Histogram::count_between(std::int64_t lo, std::int64_t hi) const noexcept {
  std::int64_t n = 0;
  for (int b = 0; b < kBins; ++b) {
    const std::int64_t up = bin_upper(b);
    if (up >= lo && up < hi) n += bins_[static_cast<std::size_t>(b)];
  }
  return n;
}

void Histogram::reset() noexcept { *this = Histogram(); }

std::int64_t Histogram::quantile(double q) const noexcept {
  if (count_ == 0) return 0;
  if (q <= 0) return min_;
  if (q >= 1) return max_;
  const auto rank = static_cast<std::int64_t>(std::ceil(q * static_cast<double>(count_)));
  std::int64_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[static_cast<std::size_t>(b)];
    if (seen >= rank) {
      const std::int64_t up = bin_upper(b);
      return up < max_ ? (up > min_ ? up : min_) : max_;
    }
  }
  return max_;
}

}  // namespace omniexec
