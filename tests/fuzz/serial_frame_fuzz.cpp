// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Fuzz harness "serial_frame": the serial joystick's frame parser
// (plugins/driver/serial_joystick/frame_parser.hpp), as the driver's I/O
// thread uses it on what the device sends. The input is the byte stream; its
// first byte chooses how it is cut into reads (1 to 64 bytes each), the rest
// is fed to a LineSplitter read by read. Every line is also classified
// alone (parse_device_line) and the whole input is tried as a host-to-device
// frame (parse_feedback_frame).
//
// Checked: a frame reported good has every count in 0..2000; the splitter's
// counts add up to the lines it saw and its good frames are exactly the
// good lines (lines longer than kMaxLine are malformed without a parse);
// an accepted feedback frame formats back to the same counts; and the
// formatter's output for counts taken from the input (clamped) parses back.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "frame_parser.hpp"
#include "fuzz_support.hpp"

namespace {

namespace sj = omniexec::serial_joystick;
constexpr const char* kHarness = "serial_frame";

bool counts_in_range(const sj::DeviceFrame& f) {
  return std::all_of(f.counts.begin(), f.counts.end(),
                     [](int c) { return c >= sj::kCountMin && c <= sj::kCountMax; });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 64;
  const char* bytes = reinterpret_cast<const char*>(data + 1);
  const std::size_t n = size - 1;

  // The stream, read by read.
  sj::LineSplitter splitter;
  std::uint64_t frames = 0;
  for (std::size_t at = 0; at < n; at += chunk) {
    splitter.feed(bytes + at, std::min(chunk, n - at), [&](const sj::DeviceFrame& f) {
      OMNIEXEC_FUZZ_CHECK(kHarness, counts_in_range(f), "a good frame with a count outside 0..2000");
      ++frames;
    });
  }

  // The same lines one by one: what the splitter should have said.
  std::uint64_t lines = 0, good = 0, long_lines = 0;
  const std::string_view all(bytes, n);
  std::size_t start = 0;
  for (;;) {
    const std::size_t lf = all.find('\n', start);
    if (lf == std::string_view::npos) break;
    const std::string_view line = all.substr(start, lf - start);
    ++lines;
    if (line.size() > sj::kMaxLine) {
      ++long_lines;
    } else {
      sj::DeviceFrame f;
      f.counts.fill(-1);
      const sj::LineStatus st = sj::parse_device_line(line, f);
      OMNIEXEC_FUZZ_CHECK(kHarness, sj::to_string(st)[0] != '?', "an unknown line status");
      if (st == sj::LineStatus::kOk) {
        OMNIEXEC_FUZZ_CHECK(kHarness, counts_in_range(f), "parse_device_line: ok with a count outside 0..2000");
        ++good;
      }
    }
    start = lf + 1;
  }
  const std::size_t tail = n - start;
  const sj::LineCounts& c = splitter.counts();
  OMNIEXEC_FUZZ_CHECK(kHarness, c.ok == frames && c.ok == good, "good frames: splitter " + std::to_string(c.ok) +
                                                                     ", callbacks " + std::to_string(frames) +
                                                                     ", lines " + std::to_string(good));
  // A long line counts once when it overflows, also while still unterminated.
  const std::uint64_t tail_long = tail > sj::kMaxLine ? 1 : 0;
  OMNIEXEC_FUZZ_CHECK(kHarness, c.ok + c.malformed + c.truncated + c.out_of_range == lines + tail_long,
                      "classified lines do not add up to " + std::to_string(lines) + " (+" +
                          std::to_string(tail_long) + " unterminated long)");
  OMNIEXEC_FUZZ_CHECK(kHarness, splitter.pending() == (tail > sj::kMaxLine ? 0 : tail), "pending bytes");
  (void)long_lines;

  // The whole input as a feedback frame.
  std::array<int, sj::kFeedbackFields> fb{};
  if (sj::parse_feedback_frame(all, fb)) {
    char buf[sj::kFeedbackFrameMax];
    const std::size_t len = sj::format_feedback_frame(fb, buf);
    std::array<int, sj::kFeedbackFields> again{};
    OMNIEXEC_FUZZ_CHECK(kHarness, sj::parse_feedback_frame(std::string_view(buf, len), again) && again == fb,
                        "an accepted feedback frame does not format back to its counts");
  }

  // The formatter on counts from the input (any int), clamped.
  if (n >= sizeof(int) * sj::kFeedbackFields) {
    std::array<int, sj::kFeedbackFields> counts{};
    std::memcpy(counts.data(), bytes, sizeof(int) * sj::kFeedbackFields);
    char buf[sj::kFeedbackFrameMax];
    const std::size_t len = sj::format_feedback_frame(counts, buf);
    OMNIEXEC_FUZZ_CHECK(kHarness, len <= 22, "feedback frame longer than 22 bytes");
    std::array<int, sj::kFeedbackFields> back{};
    OMNIEXEC_FUZZ_CHECK(kHarness, sj::parse_feedback_frame(std::string_view(buf, len), back),
                        "a formatted feedback frame does not parse");
    for (int k = 0; k < sj::kFeedbackFields; ++k) {
      const std::size_t i = static_cast<std::size_t>(k);
      OMNIEXEC_FUZZ_CHECK(kHarness, back[i] == std::clamp(counts[i], sj::kCountMin, sj::kCountMax),
                          "a formatted count does not read back clamped");
    }
  }
  return 0;
}
