// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// The dds_joystick task's check of one received sticks sample (the "accept"
// rule of dds_joystick.cpp and its README), apart from the DDS entities so
// that a test or a fuzzer (tests/fuzz/dds_sample_fuzz.cpp) can call it with
// any bytes. Pure: no I/O, no allocation, no exception. The rules, in order,
// the first one broken naming the verdict:
//
//   non-finite    a NaN or infinite t, left, right, body, rate or valid
//   out of range  |left|, |right| > stick, |body| > body, |rate| > rate, valid not 0 or 1
//   out of order  the same writer as the last accepted sample, seq not above its seq
//   stale         max_age_ns > 0 and |wall_ns - stamp_ns| > max_age_ns (the
//                 difference saturated, not overflowing, for any stamp_ns)
#pragma once

#include <dds/dds.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "omniexec_signals.h"

namespace omniexec::plugins::dds_joystick {

enum class SampleVerdict : std::uint8_t { kAccept, kNonFinite, kOutOfRange, kOutOfOrder, kStale };

/// The task's validated limits (parameters stick_limit, body_limit,
/// rate_limit, max_age).
struct SampleLimits {
  double stick = 0;             ///< rad
  double body = 0;              ///< rad
  double rate = 0;              ///< rad/s
  std::int64_t max_age_ns = 0;  ///< 0: no age check
};

/// The last accepted sample's writer and seq (writer 0: none yet).
struct SampleOrder {
  dds_instance_handle_t writer = 0;
  std::uint64_t seq = 0;
};

inline bool finite_all(const double* v, int n) noexcept {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

/// wall_ns - stamp_ns, saturated to the int64 range: a writer can send any
/// stamp_ns, and the plain difference would overflow (undefined behaviour)
/// for one more than 2^63 ns from this host's clock.
inline std::int64_t stamp_difference(std::int64_t wall_ns, std::int64_t stamp_ns) noexcept {
  std::int64_t d = 0;
  if (__builtin_sub_overflow(wall_ns, stamp_ns, &d)) {
    return stamp_ns < 0 ? std::numeric_limits<std::int64_t>::max() : std::numeric_limits<std::int64_t>::min();
  }
  return d;
}

inline bool within(const double* v, int n, double limit) noexcept {
  for (int i = 0; i < n; ++i)
    if (!(std::abs(v[i]) <= limit)) return false;
  return true;
}

/// The verdict on sample `s` of writer `writer`, taken at this host's
/// CLOCK_REALTIME `wall_ns`, after the accepted samples summed up in `last`.
inline SampleVerdict check_sample(const omniexec_dds_Sticks& s, dds_instance_handle_t writer,
                                  const SampleOrder& last, const SampleLimits& limits,
                                  std::int64_t wall_ns) noexcept {
  if (!std::isfinite(s.t) || !finite_all(s.left, 2) || !finite_all(s.right, 2) || !finite_all(s.body, 2) ||
      !finite_all(s.rate, 4) || !std::isfinite(s.valid)) {
    return SampleVerdict::kNonFinite;
  }
  if (!within(s.left, 2, limits.stick) || !within(s.right, 2, limits.stick) || !within(s.body, 2, limits.body) ||
      !within(s.rate, 4, limits.rate) || (s.valid != 0.0 && s.valid != 1.0)) {
    return SampleVerdict::kOutOfRange;
  }
  // seq strictly increasing per writer (a restarted joystick is a new writer).
  if (writer == last.writer && s.seq <= last.seq) return SampleVerdict::kOutOfOrder;
  if (limits.max_age_ns > 0) {
    const std::int64_t d = stamp_difference(wall_ns, s.stamp_ns);
    if (d > limits.max_age_ns || d < -limits.max_age_ns) return SampleVerdict::kStale;
  }
  return SampleVerdict::kAccept;
}

/// The sample's latency as the task reports it (sample_latency): the
/// receiving host's CLOCK_REALTIME `wall_ns` minus the sample's stamp_ns, s
/// (saturated at about +-292 years).
inline double sample_latency(const omniexec_dds_Sticks& s, std::int64_t wall_ns) noexcept {
  return static_cast<double>(stamp_difference(wall_ns, s.stamp_ns)) * 1e-9;
}

}  // namespace omniexec::plugins::dds_joystick
