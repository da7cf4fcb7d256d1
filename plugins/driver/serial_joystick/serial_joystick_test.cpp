// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Tests of the "serial_joystick" driver:
// - the frame parser (frame_parser.hpp) on a good frame and on each kind of
//   bad line, the line splitter across reads, the feedback frame format;
// - end to end through the real loader (PluginHarness) against a
//   pseudo-terminal (openpty) whose master side plays the device: good
//   frames give the stick angles with the exact scaling, every kind of bad
//   frame is dropped and counted while valid stays 1, a frame split across
//   two writes parses, silence gives valid 0 and link_lost 1, frames coming
//   back recover, and the feedback frames the plugin writes carry the
//   torques given.
//
//   angle_j = s_j (n_{c_j} - 1000) k,   a_{c_j} = 1000 + round(p s_j tau_j / k_tau)
//
// The I/O thread runs on its own: the tests step the plugin and poll, with a
// bounded wait, until the expected count or value appears. No assertion is
// on a wall-clock duration; the silence test necessarily waits for more
// than its (50 ms) timeout.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <stdlib.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <thread>

#include "frame_parser.hpp"
#include "omniexec/plugin.hpp"
#include "omniexec/plugin_harness.hpp"

namespace omniexec {
namespace {

namespace sj = serial_joystick;
using sj::LineStatus;
using omniexec::PluginHarness;

// Angles are one product of a small integer and a constant: exact up to the
// rounding of the constant's product.
constexpr double kTol = 1e-12;
// Bounded wait for something the I/O thread does (generous for a loaded CI
// machine: the tests poll and normally finish in milliseconds).
constexpr auto kMaxWait = std::chrono::seconds(10);

constexpr double kPi = 3.14159265358979323846;
constexpr double kStickK = 2.0 * kPi / 4096.0;  // default stick_rad_per_count
constexpr double kImuK = kPi / 2000.0;           // default imu_rad_per_count

constexpr std::string_view kGood = "ia1100b900c1000d1500p1200r700o\r\n";

// ---------------------------------------------------------------- parser

LineStatus classify(std::string_view line) {
  sj::DeviceFrame f;
  return sj::parse_device_line(line, f);
}

TEST(FrameParser, GoodFrame) {
  sj::DeviceFrame f;
  ASSERT_EQ(sj::parse_device_line("ia1100b900c1000d1500p1200r700o\r", f), LineStatus::kOk);
  EXPECT_EQ(f.counts, (std::array<int, 6>{1100, 900, 1000, 1500, 1200, 700}));
  // The limits of the range and leading zeros are values like any other.
  ASSERT_EQ(sj::parse_device_line("ia0b2000c0d2000p0000r1o\r", f), LineStatus::kOk);
  EXPECT_EQ(f.counts, (std::array<int, 6>{0, 2000, 0, 2000, 0, 1}));
}

TEST(FrameParser, MalformedKinds) {
  const char* cases[] = {
      "xa1000b1000c1000d1000p1000r1000o\r",   // bad start letter
      "ia1000b1000x1000d1000p1000r1000o\r",   // bad letter
      "ia1000c1000b1000d1000p1000r1000o\r",   // letters out of order
      "ia1000b10z0c1000d1000p1000r1000o\r",   // non-digit
      "ia1000b1000c1000d1000p1000r10.0o\r",   // non-digit (decimal point)
      "ia-100b1000c1000d1000p1000r1000o\r",   // non-digit (sign)
      "ia1000b1000c1000d1000p1000o\r",        // missing field (r)
      "ia1000b1000c1000p1000r1000o\r",        // missing field (d)
      "iab1000c1000d1000p1000r1000o\r",       // empty field (a)
      "ia1000b1000c1000d1000p1000r1000o1\r",  // extra characters after 'o'
      "ia1000b1000c1000d1000p1000r1000oo\r",  // extra characters after 'o'
      "ia1000b1000c1000d1000p1000r1000o\r\r", // extra CR
      "ia1000b1000c1000d1000p1000r1000s1o\r", // an extra field
      "ia1000b1000c1000d1000p1000r1000o",     // LF without CR
      "ia1000000b1000c1000d1000p1000r1000o\r",// over-long field (7 digits)
      " \r",                                  // the firmware's blank banner line
      "IMU connected\r",                      // a firmware banner line
  };
  for (const char* c : cases) EXPECT_EQ(classify(c), LineStatus::kMalformed) << c;
}

// Every proper prefix of a good frame, ended by CR (or by nothing), is a line
// that ended early: truncated. That includes the empty line.
TEST(FrameParser, TruncatedEveryPrefix) {
  const std::string frame = "ia1100b900c1000d1500p1200r700o";
  for (std::size_t n = 0; n < frame.size(); ++n) {
    const std::string prefix = frame.substr(0, n);
    EXPECT_EQ(classify(prefix + "\r"), LineStatus::kTruncated) << prefix;
    EXPECT_EQ(classify(prefix), LineStatus::kTruncated) << prefix;
  }
}

TEST(FrameParser, OutOfRange) {
  EXPECT_EQ(classify("ia2001b1000c1000d1000p1000r1000o\r"), LineStatus::kOutOfRange);
  EXPECT_EQ(classify("ia1000b1000c1000d1000p1000r999999o\r"), LineStatus::kOutOfRange);
  EXPECT_EQ(classify("ia1000b1000c1000d5000p1000r1000o\r"), LineStatus::kOutOfRange);
  // A grammar error wins over a range error.
  EXPECT_EQ(classify("ia2001b1000c1000d1000p1000r1000ox\r"), LineStatus::kMalformed);
  // So does a missing CR.
  EXPECT_EQ(classify("ia2001b1000c1000d1000p1000r1000o"), LineStatus::kMalformed);
}

TEST(LineSplitter, FrameSplitAcrossFeedsByteByByte) {
  sj::LineSplitter s;
  int frames = 0;
  sj::DeviceFrame last;
  const std::string stream = std::string(kGood) + "ia1b2c3d4p5r6o\r\n";
  for (char c : stream) {
    s.feed(&c, 1, [&](const sj::DeviceFrame& f) {
      last = f;
      ++frames;
    });
  }
  EXPECT_EQ(frames, 2);
  EXPECT_EQ(last.counts, (std::array<int, 6>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(s.counts().ok, 2u);
  EXPECT_EQ(s.counts().malformed + s.counts().truncated + s.counts().out_of_range, 0u);
  EXPECT_EQ(s.pending(), 0u);
}

TEST(LineSplitter, CountsEachKindAndOverlongLinesOnce) {
  sj::LineSplitter s;
  int frames = 0;
  const std::string overlong(3 * sj::kMaxLine, '7');
  const std::string stream = "ia1000b1000x1000d1000p1000r1000o\r\n"  // malformed
                             "ia1000b10\r\n"                          // truncated
                             "ia2001b1000c1000d1000p1000r1000o\r\n"   // out of range
                             + overlong + "\r\n"                      // malformed (once)
                             + std::string(kGood);                    // good
  s.feed(stream.data(), stream.size(), [&](const sj::DeviceFrame&) { ++frames; });
  EXPECT_EQ(frames, 1);
  EXPECT_EQ(s.counts().ok, 1u);
  EXPECT_EQ(s.counts().malformed, 2u);
  EXPECT_EQ(s.counts().truncated, 1u);
  EXPECT_EQ(s.counts().out_of_range, 1u);
}

TEST(FeedbackFrame, FormatClampsAndParsesBack) {
  char buf[sj::kFeedbackFrameMax];
  const std::size_t n = sj::format_feedback_frame({1000, 0, 2000, 7}, buf);
  EXPECT_EQ(std::string_view(buf, n), "ia1000b0c2000d7o");
  EXPECT_EQ(std::string_view(buf, sj::format_feedback_frame({-5, 2500, 1234, 999}, buf)),
            "ia0b2000c1234d999o");
  std::array<int, 4> c{};
  ASSERT_TRUE(sj::parse_feedback_frame("ia1250b950c1050d900o", c));
  EXPECT_EQ(c, (std::array<int, 4>{1250, 950, 1050, 900}));
  EXPECT_FALSE(sj::parse_feedback_frame("ia1250b950c1050d900", c));    // truncated
  EXPECT_FALSE(sj::parse_feedback_frame("ia1250b950c1050d2001o", c));  // out of range
  EXPECT_FALSE(sj::parse_feedback_frame("ia1250b950d1050c900o", c));   // order
  EXPECT_FALSE(sj::parse_feedback_frame("ia1250b950c1050d900o\r\n", c));  // no line end
}

// ------------------------------------------------------------ end to end

std::string config_error(const std::string& params_yaml) {
  try {
    PluginHarness h("serial_joystick", params_yaml);
    h.configure();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << text << "' lacks '" << part << "'";
}

// A pseudo-terminal pair; the master plays the joystick.
class Pty {
 public:
  Pty() {
    if (::openpty(&master_, &slave_, nullptr, nullptr, nullptr) != 0) return;
    const char* name = ::ptsname(master_);
    if (name != nullptr) path_ = name;
    ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
  }
  ~Pty() {
    if (slave_ >= 0) ::close(slave_);
    if (master_ >= 0) ::close(master_);
  }
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;

  bool ok() const { return master_ >= 0 && !path_.empty(); }
  // The device goes away (as a USB unplug does): the slave side hangs up.
  void hang_up() {
    ::close(master_);
    master_ = -1;
  }
  const std::string& path() const { return path_; }

  // The device sends bytes (one write each call).
  void send(std::string_view bytes) {
    std::size_t off = 0;
    while (off < bytes.size()) {
      const ssize_t n = ::write(master_, bytes.data() + off, bytes.size() - off);
      if (n > 0) {
        off += static_cast<std::size_t>(n);
      } else {
        pollfd p{master_, POLLOUT, 0};
        ::poll(&p, 1, 10);
      }
    }
  }

  // True once the slave's input queue is empty: the plugin has read all.
  bool drained() const {
    int n = 0;
    return ::ioctl(slave_, FIONREAD, &n) == 0 && n == 0;
  }

  // Appends what the plugin wrote (the device's receive side).
  void receive(std::string& into) {
    char buf[4096];
    for (;;) {
      const ssize_t n = ::read(master_, buf, sizeof buf);
      if (n <= 0) return;
      into.append(buf, static_cast<std::size_t>(n));
    }
  }

 private:
  int master_ = -1;
  int slave_ = -1;
  std::string path_;
};

// Step the plugin until `done()` holds; false after kMaxWait.
bool step_until(PluginHarness& h, const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + kMaxWait;
  while (std::chrono::steady_clock::now() < deadline) {
    h.step();
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

double scalar(const PluginHarness& h, const char* port) { return h.output<Scalar>(port).value; }

std::string device_params(const Pty& pty, const std::string& more = "") {
  return "{device: '" + pty.path() + "'" + (more.empty() ? "" : ", " + more) + "}";
}

TEST(SerialJoystick, DescriptorPortsAndDefaults) {
  PluginHarness h("serial_joystick");
  EXPECT_STREQ(h.descriptor().name, "serial_joystick");
  EXPECT_STREQ(h.descriptor().category, "driver");
  EXPECT_EQ(h.descriptor().kind, PluginKind::Task);
  const auto& in = h.spec().inputs();
  ASSERT_EQ(in.size(), 1u);
  EXPECT_EQ(in[0].name, "haptic_feedback");
  EXPECT_EQ(in[0].type, SignalType::HapticFeedback);
  EXPECT_TRUE(in[0].optional);
  const auto& out = h.spec().outputs();
  ASSERT_EQ(out.size(), 9u);
  EXPECT_EQ(out[0].name, "sticks");
  EXPECT_EQ(out[0].type, SignalType::Sticks);
  const char* scalars[] = {"link_lost", "frames_ok", "frames_malformed", "frames_truncated",
                           "frames_out_of_range", "feedback_sent", "feedback_limited",
                           "io_errors"};
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(out[i + 1].name, scalars[i]);
    EXPECT_EQ(out[i + 1].type, SignalType::Scalar);
  }
  for (const auto& p : h.spec().params()) {
    EXPECT_FALSE(p.unit.empty()) << p.name;
    EXPECT_FALSE(p.doc.empty()) << p.name;
    EXPECT_FALSE(p.tunable) << p.name;
    if (p.name == "stick_rad_per_count") {
      EXPECT_DOUBLE_EQ(p.default_numbers.at(0), kStickK);
    }
    if (p.name == "imu_rad_per_count") {
      EXPECT_DOUBLE_EQ(p.default_numbers.at(0), kImuK);
    }
    if (p.name == "torque_per_count") {
      EXPECT_DOUBLE_EQ(p.default_numbers.at(0), 0.441 / 1000);
    }
    if (p.name == "silence_timeout") {
      EXPECT_DOUBLE_EQ(p.default_numbers.at(0), 0.1);
    }
  }
}

TEST(SerialJoystick, MissingDeviceIsAConfigErrorNamingPathAndErrno) {
  std::string e = config_error("{device: /nonexistent/ttyUSB9}");
  expect_contains(e, "/nonexistent/ttyUSB9");
  expect_contains(e, "No such file or directory");
  e = config_error("{device: /dev/null}");  // exists, but is no serial device
  expect_contains(e, "/dev/null");
  expect_contains(e, "tcgetattr");
}

TEST(SerialJoystick, RefusesBadParameters) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  std::string e = config_error(device_params(pty, "stick_channels: [1, 1, 3, 4]"));
  expect_contains(e, "stick_channels = [1, 1, 3, 4] must be a permutation of 1..4");
  e = config_error(device_params(pty, "stick_channels: [1, 2.5, 3, 4]"));
  expect_contains(e, "stick_channels");
  e = config_error(device_params(pty, "body_channels: [2, 2]"));
  expect_contains(e, "body_channels = [2, 2] must be a permutation of 1..2");
  e = config_error(device_params(pty, "stick_signs: [1, 0.5, 1, 1]"));
  expect_contains(e, "stick_signs[1] = 0.5 must be -1 or +1");
  e = config_error(device_params(pty, "body_signs: [0, 1]"));
  expect_contains(e, "body_signs[0] = 0 must be -1 or +1");
  e = config_error(device_params(pty, "torque_polarity: 0"));
  expect_contains(e, "torque_polarity = 0 must be -1 or +1");
  e = config_error(device_params(pty, "stick_rad_per_count: 0"));
  expect_contains(e, "stick_rad_per_count = 0");
  e = config_error(device_params(pty, "silence_timeout: 0"));  // declared range [0.001, 10]
  expect_contains(e, "silence_timeout");
  e = config_error("{device: ''}");
  expect_contains(e, "device is empty");
  EXPECT_EQ(config_error(device_params(pty)), "<no error>");
}

// Default mapping: left.x <- M2 (sign -1), left.y <- M1 (-1), right.x <- M3
// (+1), right.y <- M4 (+1), roll <- p (-1), pitch <- r (-1). The frame
// (M1..M4, P, R) = (1100, 900, 1000, 1500, 1200, 700) gives
//   left.x  = -(900 - 1000) k  = 100 k      left.y = -(1100 - 1000) k = -100 k
//   right.x =  (1000 - 1000) k = 0          right.y = (1500 - 1000) k = 500 k
//   roll    = -(1200 - 1000) k_imu = -200 k_imu   pitch = -(700 - 1000) k_imu = 300 k_imu
TEST(SerialJoystick, GoodFramesGiveStickAnglesWithExactScaling) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  PluginHarness h("serial_joystick", device_params(pty, "silence_timeout: 10"));
  h.configure();
  h.activate();
  const Sticks& s = h.output<Sticks>("sticks");
  EXPECT_EQ(s.valid, 0.0);  // no frame yet
  EXPECT_EQ(scalar(h, "link_lost"), 1.0);
  pty.send(kGood);
  ASSERT_TRUE(step_until(h, [&] { return scalar(h, "frames_ok") == 1.0; }));
  EXPECT_EQ(s.valid, 1.0);
  EXPECT_EQ(scalar(h, "link_lost"), 0.0);
  EXPECT_NEAR(s.left[0], 100 * kStickK, kTol);
  EXPECT_NEAR(s.left[1], -100 * kStickK, kTol);
  EXPECT_NEAR(s.right[0], 0.0, kTol);
  EXPECT_NEAR(s.right[1], 500 * kStickK, kTol);
  EXPECT_NEAR(s.body[0], -200 * kImuK, kTol);
  EXPECT_NEAR(s.body[1], 300 * kImuK, kTol);
  for (double r : s.rate) EXPECT_EQ(r, 0.0);  // first frame: no difference yet
  // The same frame again: a finite difference of zero.
  pty.send(kGood);
  ASSERT_TRUE(step_until(h, [&] { return scalar(h, "frames_ok") == 2.0; }));
  for (double r : s.rate) EXPECT_EQ(r, 0.0);
  // M4 up by 100 counts: right.y rate > 0 (its size depends on the arrival
  // times, measured on the wall clock); the others stay zero.
  pty.send("ia1100b900c1000d1600p1200r700o\r\n");
  ASSERT_TRUE(step_until(h, [&] { return scalar(h, "frames_ok") == 3.0; }));
  EXPECT_NEAR(s.right[1], 600 * kStickK, kTol);
  EXPECT_GT(s.rate[3], 0.0);
  EXPECT_TRUE(std::isfinite(s.rate[3]));
  EXPECT_EQ(s.rate[0], 0.0);
  EXPECT_EQ(s.rate[1], 0.0);
  EXPECT_EQ(s.rate[2], 0.0);
  EXPECT_EQ(scalar(h, "frames_malformed") + scalar(h, "frames_truncated") +
                scalar(h, "frames_out_of_range") + scalar(h, "io_errors"),
            0.0);
}

// A custom mapping and scaling: identity channels, all signs +1, centre
// counts moved, other scale factors: angle = (n - n0) k.
TEST(SerialJoystick, CustomMappingAndScaling) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  PluginHarness h("serial_joystick",
                  device_params(pty, "silence_timeout: 10, stick_channels: [1, 2, 3, 4], "
                                     "stick_signs: [1, 1, 1, 1], body_channels: [2, 1], "
                                     "body_signs: [1, -1], stick_rad_per_count: 0.002, "
                                     "imu_rad_per_count: 0.001, "
                                     "centre_counts: [1000, 1010, 990, 1000, 1000, 1020]"));
  h.configure();
  h.activate();
  pty.send(kGood);  // (1100, 900, 1000, 1500, 1200, 700)
  ASSERT_TRUE(step_until(h, [&] { return scalar(h, "frames_ok") == 1.0; }));
  const Sticks& s = h.output<Sticks>("sticks");
  EXPECT_NEAR(s.left[0], (1100 - 1000) * 0.002, kTol);
  EXPECT_NEAR(s.left[1], (900 - 1010) * 0.002, kTol);
  EXPECT_NEAR(s.right[0], (1000 - 990) * 0.002, kTol);
  EXPECT_NEAR(s.right[1], (1500 - 1000) * 0.002, kTol);
  EXPECT_NEAR(s.body[0], (700 - 1020) * 0.001, kTol);     // roll <- r, sign +1
  EXPECT_NEAR(s.body[1], -(1200 - 1000) * 0.001, kTol);   // pitch <- p, sign -1
}

// Every kind of bad line is dropped and counted; the last good frame stays
// in force and valid stays 1 (silence_timeout is 10 s here, so the test does
// not depend on how fast it runs).
TEST(SerialJoystick, BadFramesAreDroppedAndCountedValidStaysOne) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  PluginHarness h("serial_joystick", device_params(pty, "silence_timeout: 10"));
  h.configure();
  h.activate();
  const Sticks& s = h.output<Sticks>("sticks");
  pty.send(kGood);
  ASSERT_TRUE(step_until(h, [&] { return scalar(h, "frames_ok") == 1.0; }));
  const double left_x = s.left[0];
  const char* malformed[] = {
      "ia1000b1000x1000d1000p1000r1000o\r\n",   // bad letter
      "ia1000c1000b1000d1000p1000r1000o\r\n",   // order
      "ia1000b10z0c1000d1000p1000r1000o\r\n",   // non-digit
      "ia-100b1000c1000d1000p1000r1000o\r\n",   // sign
      "ia1000b1000c1000d1000p1000o\r\n",        // missing field
      "iab1000c1000d1000p1000r1000o\r\n",       // empty field
      "ia1000b1000c1000d1000p1000r1000oX\r\n",  // extra characters
      "ia1000b1000c1000d1000p1000r1000o\n",     // LF without CR
      "ia1000000b1000c1000d1000p1000r1000o\r\n" // over-long field
  };
  const char* truncated[] = {"ia1000b1000c10\r\n", "\r\n", "ia1000b1000c1000d1000p1000r1000\r\n"};
  const char* out_of_range[] = {"ia2001b1000c1000d1000p1000r1000o\r\n",
                                "ia1000b1000c1000d1000p1000r99999o\r\n"};
  for (const char* f : malformed) pty.send(f);
  pty.send(std::string(200, 'x') + "\r\n");  // over-long line: malformed, counted once
  for (const char* f : truncated) pty.send(f);
  for (const char* f : out_of_range) pty.send(f);
  const double n_malformed = std::size(malformed) + 1;
  const double n_truncated = std::size(truncated);
  const double n_range = std::size(out_of_range);
  bool valid_throughout = true;
  ASSERT_TRUE(step_until(h, [&] {
    valid_throughout = valid_throughout && s.valid == 1.0 && s.left[0] == left_x;
    return scalar(h, "frames_malformed") == n_malformed &&
           scalar(h, "frames_truncated") == n_truncated &&
           scalar(h, "frames_out_of_range") == n_range;
  })) << "malformed " << scalar(h, "frames_malformed") << ", truncated "
      << scalar(h, "frames_truncated") << ", out of range " << scalar(h, "frames_out_of_range");
  EXPECT_TRUE(valid_throughout);
  EXPECT_EQ(scalar(h, "frames_ok"), 1.0);
  EXPECT_EQ(scalar(h, "link_lost"), 0.0);
  EXPECT_NEAR(s.left[0], 100 * kStickK, kTol);  // the good frame's value, untouched
  // A good frame after the bad ones still parses (the parser resynchronises
  // at every line end).
  pty.send("ia1000b1000c1000d1000p1000r1000o\r\n");
  ASSERT_TRUE(step_until(h, [&] { return scalar(h, "frames_ok") == 2.0; }));
  EXPECT_EQ(s.left[0], 0.0);
  EXPECT_EQ(scalar(h, "frames_malformed"), n_malformed);
}

// A frame split across two writes parses once its second part arrives; the
// first part alone changes nothing.
TEST(SerialJoystick, FrameSplitAcrossTwoWritesParses) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  PluginHarness h("serial_joystick", device_params(pty, "silence_timeout: 10"));
  h.configure();
  h.activate();
  pty.send("ia1000b1000c1000d1000p1000r1000o\r\n");
  ASSERT_TRUE(step_until(h, [&] { return scalar(h, "frames_ok") == 1.0; }));
  const std::string_view frame = kGood;
  pty.send(frame.substr(0, 13));  // "ia1100b900c10"
  // Let the plugin read the first part on its own: the slave's input queue
  // empty, and still empty a little later (the pty hands written bytes to
  // the slave asynchronously, so one empty look could come too early).
  ASSERT_TRUE(step_until(h, [&] { return pty.drained(); }));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(step_until(h, [&] { return pty.drained(); }));
  h.step();
  const Sticks& s = h.output<Sticks>("sticks");
  EXPECT_EQ(scalar(h, "frames_ok"), 1.0);
  EXPECT_EQ(scalar(h, "frames_truncated") + scalar(h, "frames_malformed"), 0.0);
  EXPECT_EQ(s.left[0], 0.0);
  pty.send(frame.substr(13));  // "00d1500p1200r700o\r\n"
  ASSERT_TRUE(step_until(h, [&] { return scalar(h, "frames_ok") == 2.0; }));
  EXPECT_NEAR(s.left[0], 100 * kStickK, kTol);
  EXPECT_NEAR(s.right[1], 500 * kStickK, kTol);
  EXPECT_EQ(scalar(h, "frames_truncated") + scalar(h, "frames_malformed"), 0.0);
}

// Silence longer than the timeout: valid 0, link_lost 1, sticks centred;
// frames coming back recover.
TEST(SerialJoystick, SilenceTriggersTheFailsafeAndFramesRecover) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  PluginHarness h("serial_joystick", device_params(pty, "silence_timeout: 0.05"));
  h.configure();
  h.activate();
  const Sticks& s = h.output<Sticks>("sticks");
  pty.send(kGood);
  ASSERT_TRUE(step_until(h, [&] { return s.valid == 1.0; }));
  EXPECT_EQ(scalar(h, "link_lost"), 0.0);
  // Silence: bounded polling until the failsafe shows (takes > 50 ms).
  ASSERT_TRUE(step_until(h, [&] { return s.valid == 0.0; }));
  EXPECT_EQ(scalar(h, "link_lost"), 1.0);
  EXPECT_EQ(s.left[0], 0.0);
  EXPECT_EQ(s.left[1], 0.0);
  EXPECT_EQ(s.right[0], 0.0);
  EXPECT_EQ(s.right[1], 0.0);
  EXPECT_EQ(s.body[0], 0.0);
  EXPECT_EQ(s.body[1], 0.0);
  for (double r : s.rate) EXPECT_EQ(r, 0.0);
  // Recovery.
  pty.send(kGood);
  ASSERT_TRUE(step_until(h, [&] { return s.valid == 1.0; }));
  EXPECT_EQ(scalar(h, "link_lost"), 0.0);
  EXPECT_EQ(scalar(h, "frames_ok"), 2.0);
  EXPECT_NEAR(s.left[0], 100 * kStickK, kTol);
  for (double r : s.rate) EXPECT_EQ(r, 0.0);  // first frame after a gap: no difference
}

// The device hangs up (the pty master closes, as an unplugged USB adapter
// does): one I/O error is counted, the failsafe engages, the plugin keeps
// running (it retries opening the device every 0.5 s).
TEST(SerialJoystick, HangUpCountsAnIoErrorAndEngagesTheFailsafe) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  PluginHarness h("serial_joystick", device_params(pty, "silence_timeout: 0.05"));
  h.configure();
  h.activate();
  const Sticks& s = h.output<Sticks>("sticks");
  pty.send(kGood);
  ASSERT_TRUE(step_until(h, [&] { return s.valid == 1.0; }));
  EXPECT_EQ(scalar(h, "io_errors"), 0.0);
  pty.hang_up();
  ASSERT_TRUE(step_until(h, [&] { return scalar(h, "io_errors") >= 1.0 && s.valid == 0.0; }));
  EXPECT_EQ(scalar(h, "link_lost"), 1.0);
}

// Splits what the plugin wrote into frames "i...o"; false on anything else.
bool split_feedback(std::string& bytes, std::array<int, 4>& last, int& frames, int& bad) {
  bool any = false;
  for (;;) {
    const std::size_t o = bytes.find('o');
    if (o == std::string::npos) return any;
    std::array<int, 4> c{};
    if (sj::parse_feedback_frame(std::string_view(bytes).substr(0, o + 1), c)) {
      last = c;
      ++frames;
      any = true;
    } else {
      ++bad;
    }
    bytes.erase(0, o + 1);
  }
}

// Read the plugin's feedback frames until one equals `want`.
bool receive_until(PluginHarness& h, Pty& pty, const std::array<int, 4>& want, int& bad) {
  std::string bytes;
  std::array<int, 4> last{};
  int frames = 0;
  return step_until(h, [&] {
    pty.receive(bytes);
    split_feedback(bytes, last, frames, bad);
    return frames > 0 && last == want;
  });
}

// Identity channels, signs +1, polarity +1, 1 mN m per count:
//   a = 1000 + 0.1 / 0.001 = 1100,  b = 1000 - 0.25 / 0.001 = 750,
//   c = 1000 + clip(2.0 / 0.001, 1000) = 2000 (clipped),  d = NaN -> 1000 (none).
TEST(SerialJoystick, FeedbackFramesCarryTheTorques) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  PluginHarness h("serial_joystick",
                  device_params(pty, "stick_channels: [1, 2, 3, 4], stick_signs: [1, 1, 1, 1], "
                                     "torque_polarity: 1, torque_per_count: 0.001, "
                                     "send_rate: 500"));
  h.configure();
  h.activate();
  int bad = 0;
  // Activated, no torque yet: the centre (none) is sent.
  ASSERT_TRUE(receive_until(h, pty, {1000, 1000, 1000, 1000}, bad));
  HapticFeedback& fb = h.input<HapticFeedback>("haptic_feedback");
  fb.tau[0] = 0.1;
  fb.tau[1] = -0.25;
  fb.tau[2] = 2.0;
  fb.tau[3] = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(receive_until(h, pty, {1100, 750, 2000, 1000}, bad));
  // The counters reach step() through the I/O thread's next hand-over, which
  // may come after the frame itself: wait for them (bounded).
  EXPECT_TRUE(step_until(h, [&] {
    return scalar(h, "feedback_limited") > 0.0 && scalar(h, "feedback_sent") > 1.0;
  }));
  EXPECT_GT(scalar(h, "feedback_limited"), 0.0);  // clipped and non-finite
  EXPECT_GT(scalar(h, "feedback_sent"), 1.0);
  EXPECT_EQ(bad, 0);
  // deactivate(): one "no torque" frame, so the device does not keep pushing.
  h.task()->deactivate();
  std::string bytes;
  std::array<int, 4> last{};
  int frames = 0;
  const auto deadline = std::chrono::steady_clock::now() + kMaxWait;
  while (!(frames > 0 && last == std::array<int, 4>{1000, 1000, 1000, 1000}) &&
         std::chrono::steady_clock::now() < deadline) {
    pty.receive(bytes);
    split_feedback(bytes, last, frames, bad);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(last, (std::array<int, 4>{1000, 1000, 1000, 1000}));
  EXPECT_EQ(bad, 0);
}

// The default mapping, polarity and scaling (k_tau = 0.441 / 1000 N m):
// tau = (lx, ly, rx, ry) = (0.0441, 0.0882, -0.0441, 0.441) N m, i.e.
// (100, 200, -100, 1000) counts; offset = p s_j tau_j / k_tau with p = -1,
// s = (-1, -1, 1, 1): (100, 200, 100, -1000), sent on the servos
// (M2, M1, M3, M4): a = 1200, b = 1100, c = 1100, d = 0.
TEST(SerialJoystick, FeedbackWithTheDefaultMapping) {
  Pty pty;
  ASSERT_TRUE(pty.ok());
  PluginHarness h("serial_joystick", device_params(pty, "send_rate: 500"));
  h.configure();
  h.activate();
  HapticFeedback& fb = h.input<HapticFeedback>("haptic_feedback");
  fb.tau[0] = 0.0441;
  fb.tau[1] = 0.0882;
  fb.tau[2] = -0.0441;
  fb.tau[3] = 0.441;
  int bad = 0;
  ASSERT_TRUE(receive_until(h, pty, {1200, 1100, 1100, 0}, bad));
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(scalar(h, "feedback_limited"), 0.0);  // 0.441 N m is the limit itself
}

}  // namespace
}  // namespace omniexec
