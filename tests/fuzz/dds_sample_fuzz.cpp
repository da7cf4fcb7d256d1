// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Fuzz harness "dds_sample": the dds_joystick task's checks of received
// sticks samples (plugins/driver/dds_joystick/sample_check.hpp), as its I/O
// thread applies them to what any DDS writer on the domain sends. Input: a
// header (the task's limits, each within its declared parameter range, and
// this host's CLOCK_REALTIME), then samples, each an omniexec_dds_Sticks as
// its bytes and one byte naming the writer (1..4). Every sample is checked
// against the last accepted one, as accept() does, and its latency computed.
//
// Checked: an accepted sample is finite and within the limits, with a seq
// above the last accepted seq of its writer, and within max_age when set.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#include "fuzz_support.hpp"
#include "sample_check.hpp"

namespace {

namespace dj = omniexec::plugins::dds_joystick;
constexpr const char* kHarness = "dds_sample";

class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  bool has(std::size_t n) const { return static_cast<std::size_t>(end_ - p_) >= n; }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    if (has(8)) {
      std::memcpy(&v, p_, 8);
      p_ += 8;
    } else {
      p_ = end_;
    }
    return v;
  }
  // A value in [0, hi].
  double in_range(double hi) { return hi * static_cast<double>(u64() >> 11) * 0x1.0p-53; }
  const std::uint8_t* take(std::size_t n) {
    const std::uint8_t* at = p_;
    p_ += n;
    return at;
  }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

constexpr double kPi = 3.14159265358979323846;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader in(data, size);
  // The declared ranges of stick_limit, body_limit, rate_limit, max_age.
  dj::SampleLimits limits;
  limits.stick = in.in_range(kPi);
  limits.body = in.in_range(kPi);
  limits.rate = in.in_range(1e4);
  const std::uint64_t age_word = in.u64();
  // max_age: off, or llround(s * 1e9) for s in (0, 3600] as configure() does.
  limits.max_age_ns = age_word % 4 == 0 ? 0 : std::llround((age_word >> 11) * 0x1.0p-53 * 3600.0 * 1e9);
  const std::int64_t wall = static_cast<std::int64_t>(in.u64() >> 1);  // CLOCK_REALTIME: >= 0

  dj::SampleOrder last;
  constexpr std::size_t kSample = sizeof(omniexec_dds_Sticks) + 1;
  while (in.has(kSample)) {
    omniexec_dds_Sticks s;
    std::memcpy(&s, in.take(sizeof s), sizeof s);
    const dds_instance_handle_t writer = 1 + *in.take(1) % 4;
    const dj::SampleVerdict v = dj::check_sample(s, writer, last, limits, wall);
    if (v != dj::SampleVerdict::kAccept) continue;
    OMNIEXEC_FUZZ_CHECK(kHarness, std::isfinite(s.t) && std::isfinite(s.valid) && (s.valid == 0 || s.valid == 1),
                        "accepted: t, valid");
    for (int j = 0; j < 2; ++j) {
      OMNIEXEC_FUZZ_CHECK(kHarness, std::abs(s.left[j]) <= limits.stick && std::abs(s.right[j]) <= limits.stick,
                          "accepted: a stick beyond the limit");
      OMNIEXEC_FUZZ_CHECK(kHarness, std::abs(s.body[j]) <= limits.body, "accepted: body beyond the limit");
    }
    for (int j = 0; j < 4; ++j)
      OMNIEXEC_FUZZ_CHECK(kHarness, std::abs(s.rate[j]) <= limits.rate, "accepted: a rate beyond the limit");
    OMNIEXEC_FUZZ_CHECK(kHarness, writer != last.writer || s.seq > last.seq, "accepted: seq not increasing");
    const double latency = dj::sample_latency(s, wall);
    OMNIEXEC_FUZZ_CHECK(kHarness, std::isfinite(latency), "latency");
    if (limits.max_age_ns > 0) {
      OMNIEXEC_FUZZ_CHECK(kHarness, std::abs(latency) <= static_cast<double>(limits.max_age_ns) * 1e-9 * (1 + 1e-12),
                          "accepted: older than max_age");
    }
    last = dj::SampleOrder{writer, s.seq};
  }
  return 0;
}
