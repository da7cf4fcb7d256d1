// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// Task "serial_joystick" (driver): the Haptic-OmniQuad joystick on its USB
// serial link (115200 baud 8N1, ASCII frames, see frame_parser.hpp and
// README.md). A non-real-time I/O thread owns the device: it reads and
// classifies the device's lines, converts each good frame to stick angles
// and stamps it with its CLOCK_MONOTONIC arrival time, and writes the
// feedback frames at `send_rate`. step() exchanges data with it through two
// preallocated triple buffers (lock-free, wait-free) and does no I/O:
//
//   angle_j = s_j (n_{c_j} - n0_{c_j}) k          j = left.x, left.y, right.x, right.y
//                                                  (k = stick_rad_per_count, c_j = stick_channels)
//   body_j  = s_j (n_{c_j} - n0_{c_j}) k_imu      j = roll, pitch (c_j = body_channels)
//   rate_j  = (angle_j - angle_j') / (t - t')     last frames of two successive reads,
//                                                  0 for the first frame after a gap > timeout
//   valid   = 1 while now - t_last <= silence_timeout, else 0 (link_lost = 1, sticks zero)
//   a_{c_j} = 1000 + round(p s_j clip(tau_j, +-1000 k_tau) / k_tau)   feedback counts,
//                                                  p = torque_polarity, k_tau = torque_per_count
//
// n the received counts, n0 the centre counts, s the signs, t the arrival
// times. The silence is measured on CLOCK_MONOTONIC, so in a simulated-time
// run this driver makes the run depend on wall time: it is meant for
// `clock: realtime` runs with a real device.

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <sys/eventfd.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>

#include "frame_parser.hpp"
#include "omniexec/format.hpp"
#include "omniexec/plugin.hpp"
#include "realtime/triple_buffer.hpp"

namespace omniexec::plugins {
namespace {

namespace sj = omniexec::serial_joystick;

constexpr double kPi = 3.14159265358979323846;
// STS3032 smart servo: 12-bit magnetic encoder, 4096 counts per turn.
constexpr double kDefaultStickRadPerCount = 2.0 * kPi / 4096.0;
// Firmware: pitch = map(pitch_deg, -90, 90, 0, 2000): 1000 counts per 90 deg.
constexpr double kDefaultImuRadPerCount = (kPi / 2.0) / 1000.0;
// STS3032 stall torque 4.5 kgf cm = 0.441 N m at the setpoint's full throw
// (+-1000 counts = +-100 % of the load range).
constexpr double kDeviceTorqueLimit = 0.441;
constexpr double kDefaultTorquePerCount = kDeviceTorqueLimit / 1000.0;
// Counts beyond full throw that still count as "at the limit" (rounding of
// tau / torque_per_count).
constexpr double kLimitSlack = 1e-6;
constexpr std::int64_t kReopenIntervalNs = 500'000'000;  // retry a lost device every 0.5 s
constexpr std::size_t kIoThreadStack = 256 * 1024;

using omniexec::format_double;

std::string list_text(std::span<const double> v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + format_double(v[i]);
  return out + "]";
}

std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// Opens and sets up the serial device: raw 115200 8N1, no flow control,
// non-blocking, not the controlling terminal; discards stale bytes. Returns
// the descriptor, or -1 with errno set and `what` naming the failed call.
int open_serial(const std::string& path, const char** what) noexcept {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    *what = "open";
    return -1;
  }
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    *what = "tcgetattr (not a serial device?)";
    const int e = errno;
    ::close(fd);
    errno = e;
    return -1;
  }
  ::cfmakeraw(&tio);  // 8 data bits, no parity, no echo, no CR/LF translation
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;  // 8N1, ignore modem lines
  // VMIN 1: with O_NONBLOCK an empty queue reads as EAGAIN (VMIN 0 would
  // read as 0, indistinguishable from a hang-up).
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, B115200) != 0 || ::cfsetospeed(&tio, B115200) != 0 ||
      ::tcsetattr(fd, TCSANOW, &tio) != 0) {
    *what = "tcsetattr 115200 8N1 raw";
    const int e = errno;
    ::close(fd);
    errno = e;
    return -1;
  }
  ::tcflush(fd, TCIOFLUSH);
  return fd;
}

// What the I/O thread hands to step(): one converted frame.
struct StickFrame {
  double angle[6] = {};  // left.x, left.y, right.x, right.y [rad], body roll, pitch [rad]
  double rate[4] = {};   // lx, ly, rx, ry [rad/s]
  std::int64_t arrival_ns = 0;  // CLOCK_MONOTONIC arrival of the read that held it
  std::uint64_t seq = 0;        // 1, 2, ... (0: none yet)
};

// What step() hands to the I/O thread: the latest feedback counts, a..d.
struct FeedbackFrame {
  std::array<int, sj::kFeedbackFields> counts{sj::kCountCentre, sj::kCountCentre,
                                              sj::kCountCentre, sj::kCountCentre};
};

class SerialJoystick final : public Task {
 public:
  /// Non-real-time: parameters and ports.
  static void describe(PluginSpec& spec) {
    spec.description(
        "Haptic-OmniQuad joystick on its USB serial link (115200 8N1 ASCII frames): "
        "sticks and body tilt in, feedback torques out; I/O thread, lock-free hand-over, "
        "silence failsafe");
    spec.param_string("device", "/dev/ttyUSB0")
        .doc("serial device path (USB serial adapter of the joystick's ESP32)");
    spec.param_double("stick_rad_per_count", kDefaultStickRadPerCount).unit("rad/count").range(0.0, 1.0)
        .doc("stick angle per servo count from centre; default 2 pi / 4096 (STS3032 12-bit "
             "encoder, the firmware sends raw servo counts minus a fixed offset)");
    spec.param_double("imu_rad_per_count", kDefaultImuRadPerCount).unit("rad/count").range(0.0, 1.0)
        .doc("joystick body angle per IMU count from centre; default pi / 2000 (firmware "
             "maps -90..90 deg to 0..2000)");
    spec.param_array("centre_counts", {1000, 1000, 1000, 1000, 1000, 1000}).unit("count")
        .range(0.0, 2000.0)
        .doc("count at zero angle for M1, M2, M3, M4, P, R (calibration; firmware centre 1000)");
    spec.param_array("stick_channels", {2, 1, 3, 4}).unit("1").range(1.0, 4.0)
        .doc("servo (1..4 = M1..M4) measuring left.x, left.y, right.x, right.y, a permutation; "
             "the same servo receives that axis' feedback torque");
    spec.param_array("stick_signs", {-1, -1, 1, 1}).unit("1").range(-1.0, 1.0)
        .doc("+1 or -1 per axis (left.x, left.y, right.x, right.y): angle = sign (n - n0) k");
    spec.param_array("body_channels", {1, 2}).unit("1").range(1.0, 2.0)
        .doc("IMU field (1 = the 'p' field, 2 = the 'r' field) giving body roll, body pitch");
    spec.param_array("body_signs", {-1, -1}).unit("1").range(-1.0, 1.0)
        .doc("+1 or -1 for body roll, body pitch");
    spec.param_double("torque_per_count", kDefaultTorquePerCount).unit("N m/count").range(0.0, 1.0)
        .doc("feedback torque per setpoint count from centre; default 0.441 / 1000 (STS3032 "
             "stall torque 0.441 N m at full throw, +-1000 counts)");
    spec.param_double("torque_polarity", -1.0).unit("1").range(-1.0, 1.0)
        .doc("+1: a setpoint count above 1000 drives the servo toward increasing position "
             "counts; -1 (default): toward decreasing counts (as the firmware's own centring "
             "spring implies)");
    spec.param_double("silence_timeout", 0.1).unit("s").range(0.001, 10.0)
        .doc("no good frame for longer than this: sticks.valid = 0, link_lost = 1 (failsafe)");
    spec.param_double("send_rate", 50.0).unit("Hz").range(1.0, 500.0)
        .doc("rate of the feedback frames written to the device (the firmware consumes at "
             "most one per loop iteration, roughly 100 Hz)");
    spec.input<HapticFeedback>(
        "haptic_feedback", "feedback torque on lx, ly, rx, ry [N m]; unconnected: none", true);
    spec.output<Sticks>("sticks",
                        "left/right x,y [rad], body roll,pitch [rad], rate [rad/s], valid");
    spec.output<Scalar>("link_lost", "1 while no good frame for > silence_timeout (and before "
                                     "the first), else 0");
    spec.output<Scalar>("frames_ok", "good frames received since activate()");
    spec.output<Scalar>("frames_malformed", "malformed lines dropped since activate()");
    spec.output<Scalar>("frames_truncated", "truncated lines dropped since activate()");
    spec.output<Scalar>("frames_out_of_range", "frames with a value outside 0..2000 dropped");
    spec.output<Scalar>("feedback_sent", "feedback frames written to the device");
    spec.output<Scalar>("feedback_limited",
                        "steps at which a torque was clipped to the device range or not finite");
    spec.output<Scalar>("io_errors", "read/write errors and lost-device events (it is reopened)");
  }

  SerialJoystick() = default;
  SerialJoystick(const SerialJoystick&) = delete;
  SerialJoystick& operator=(const SerialJoystick&) = delete;
  ~SerialJoystick() override { stop_thread(); }

  /// Non-real-time: validates the parameters, opens the device, starts the
  /// I/O thread. Throws ConfigError with the offending values.
  void configure(const Params& params, const Ports& ports, const ConfigContext& ctx) override {
    (void)ctx;
    stop_thread();
    device_ = params.get_string("device");
    if (device_.empty()) throw ConfigError("device is empty: give the serial device path");
    stick_k_ = positive(params, "stick_rad_per_count", "rad/count");
    imu_k_ = positive(params, "imu_rad_per_count", "rad/count");
    torque_k_ = positive(params, "torque_per_count", "N m/count");
    const auto centre = params.get_array("centre_counts");
    expect_size("centre_counts", centre, 6);
    for (std::size_t i = 0; i < 6; ++i) {
      if (!(centre[i] >= sj::kCountMin && centre[i] <= sj::kCountMax))
        throw ConfigError("centre_counts[" + std::to_string(i) + "] = " + format_double(centre[i]) +
                          " is outside [0, 2000]");
      centre_[i] = centre[i];
    }
    read_permutation(params, "stick_channels", 4, stick_channel_,
                     "servo M1..M4 for left.x, left.y, right.x, right.y");
    read_permutation(params, "body_channels", 2, body_channel_,
                     "IMU field p, r for body roll, body pitch");
    read_signs(params, "stick_signs", 4, stick_sign_);
    read_signs(params, "body_signs", 2, body_sign_);
    polarity_ = params.get_double("torque_polarity");
    if (polarity_ != 1.0 && polarity_ != -1.0)
      throw ConfigError("torque_polarity = " + format_double(polarity_) + " must be -1 or +1");
    const double timeout = params.get_double("silence_timeout");
    if (!(timeout >= 0.001 && timeout <= 10.0))
      throw ConfigError("silence_timeout = " + format_double(timeout) + " s is outside [0.001, 10]");
    timeout_ns_ = static_cast<std::int64_t>(std::llround(timeout * 1e9));
    const double send_rate = params.get_double("send_rate");
    if (!(send_rate >= 1.0 && send_rate <= 500.0))
      throw ConfigError("send_rate = " + format_double(send_rate) + " Hz is outside [1, 500]");
    send_period_ns_ = static_cast<std::int64_t>(std::llround(1e9 / send_rate));

    feedback_in_ = ports.connected("haptic_feedback") ? &ports.input<HapticFeedback>("haptic_feedback")
                                                      : nullptr;
    sticks_ = &ports.output<Sticks>("sticks");
    link_lost_ = &ports.output<Scalar>("link_lost");
    out_ok_ = &ports.output<Scalar>("frames_ok");
    out_malformed_ = &ports.output<Scalar>("frames_malformed");
    out_truncated_ = &ports.output<Scalar>("frames_truncated");
    out_range_ = &ports.output<Scalar>("frames_out_of_range");
    out_sent_ = &ports.output<Scalar>("feedback_sent");
    out_limited_ = &ports.output<Scalar>("feedback_limited");
    out_io_errors_ = &ports.output<Scalar>("io_errors");

    const char* what = "";
    fd_ = open_serial(device_, &what);
    if (fd_ < 0) {
      const int e = errno;
      throw ConfigError("device = '" + device_ + "': " + what + " failed: " + std::strerror(e) +
                        " (errno " + std::to_string(e) + ")");
    }
    wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    if (wake_fd_ < 0) {
      const int e = errno;
      close_device();
      throw ConfigError(std::string("eventfd failed: ") + std::strerror(e));
    }
    start_thread();
  }

  /// Non-real-time: counters restart from zero, outputs from "no link",
  /// feedback from none; the I/O thread starts sending feedback frames.
  void activate(const StepContext&) override {
    base_ok_ = ok_.load(std::memory_order_relaxed);
    base_malformed_ = malformed_.load(std::memory_order_relaxed);
    base_truncated_ = truncated_.load(std::memory_order_relaxed);
    base_range_ = out_of_range_.load(std::memory_order_relaxed);
    base_sent_ = sent_.load(std::memory_order_relaxed);
    base_io_errors_ = io_errors_.load(std::memory_order_relaxed);
    feedback_limited_ = 0;
    feedback_.back() = FeedbackFrame{};
    feedback_.publish();
    read_frames();
    active_.store(true, std::memory_order_release);
  }

  /// Real-time: no I/O, no lock, no allocation.
  void step(const StepContext&) noexcept override {
    write_feedback();
    read_frames();
  }

  /// Non-real-time: the I/O thread sends one "no torque" frame and stops
  /// sending; it goes on reading until the task is destroyed.
  void deactivate() noexcept override {
    active_.store(false, std::memory_order_release);
    wake();
  }

 private:
  // --- configure() helpers (non-real-time) ---
  static double positive(const Params& params, const char* name, const char* unit) {
    const double v = params.get_double(name);
    if (!(std::isfinite(v) && v > 0.0))
      throw ConfigError(std::string(name) + " = " + format_double(v) + " " + unit +
                        " must be finite and > 0");
    return v;
  }

  static void expect_size(const char* name, std::span<const double> v, std::size_t n) {
    if (v.size() != n)
      throw ConfigError(std::string(name) + " has " + std::to_string(v.size()) +
                        " values, expected " + std::to_string(n));
  }

  // `n` values, a permutation of 1..n; stored 0-based.
  template <std::size_t N>
  static void read_permutation(const Params& params, const char* name, std::size_t n,
                               std::array<int, N>& out, const char* meaning) {
    const auto v = params.get_array(name);
    expect_size(name, v, n);
    bool seen[N] = {};
    for (std::size_t i = 0; i < n; ++i) {
      const double x = v[i];
      const int k = static_cast<int>(x);
      if (!(x >= 1.0 && x <= static_cast<double>(n)) || static_cast<double>(k) != x ||
          seen[k - 1]) {
        throw ConfigError(std::string(name) + " = " + list_text(v) + " must be a permutation of 1.." +
                          std::to_string(n) + " (" + meaning + ")");
      }
      seen[k - 1] = true;
      out[i] = k - 1;
    }
  }

  template <std::size_t N>
  static void read_signs(const Params& params, const char* name, std::size_t n,
                         std::array<double, N>& out) {
    const auto v = params.get_array(name);
    expect_size(name, v, n);
    for (std::size_t i = 0; i < n; ++i) {
      if (v[i] != 1.0 && v[i] != -1.0)
        throw ConfigError(std::string(name) + "[" + std::to_string(i) + "] = " + format_double(v[i]) +
                          " must be -1 or +1");
      out[i] = v[i];
    }
  }

  // --- real-time side ---

  // tau_j [N m] -> a_{c_j} = 1000 + round(p s_j clip(tau_j) / k_tau), published.
  void write_feedback() noexcept {
    FeedbackFrame& f = feedback_.back();
    bool limited = false;
    for (int j = 0; j < kStickAxes; ++j) {
      const double tau = feedback_in_ != nullptr ? feedback_in_->tau[j] : 0.0;
      double offset = 0.0;  // counts from centre
      if (!std::isfinite(tau)) {
        limited = true;  // non-finite: no torque on this axis
      } else {
        offset = polarity_ * stick_sign_[j] * tau / torque_k_;
        // clip to the device range; a torque at the limit itself (e.g. the
        // haptic task's own 0.441 N m clip) is not counted as limited.
        if (std::abs(offset) > 1000.0 + kLimitSlack) limited = true;
        offset = std::clamp(offset, -1000.0, 1000.0);
      }
      f.counts[static_cast<std::size_t>(stick_channel_[j])] =
          sj::kCountCentre + static_cast<int>(std::lround(offset));
    }
    feedback_.publish();
    if (limited) ++feedback_limited_;
  }

  // Latest frame -> sticks; silence check on CLOCK_MONOTONIC; counters.
  void read_frames() noexcept {
    frames_.update();
    const StickFrame& f = frames_.front();
    const std::int64_t now = monotonic_ns();  // after update(): now >= f.arrival_ns
    const bool live = f.seq != 0 && now - f.arrival_ns <= timeout_ns_;
    Sticks& s = *sticks_;
    if (live) {
      s.left[0] = f.angle[0];
      s.left[1] = f.angle[1];
      s.right[0] = f.angle[2];
      s.right[1] = f.angle[3];
      s.body[0] = f.angle[4];
      s.body[1] = f.angle[5];
      for (int j = 0; j < 4; ++j) s.rate[j] = f.rate[j];
      s.valid = 1.0;
    } else {
      s = Sticks{};  // failsafe: centred sticks, level body, zero rates, valid = 0
    }
    link_lost_->value = live ? 0.0 : 1.0;
    out_ok_->value = since(ok_, base_ok_);
    out_malformed_->value = since(malformed_, base_malformed_);
    out_truncated_->value = since(truncated_, base_truncated_);
    out_range_->value = since(out_of_range_, base_range_);
    out_sent_->value = since(sent_, base_sent_);
    out_io_errors_->value = since(io_errors_, base_io_errors_);
    out_limited_->value = static_cast<double>(feedback_limited_);
  }

  static double since(const std::atomic<std::uint64_t>& c, std::uint64_t base) noexcept {
    return static_cast<double>(c.load(std::memory_order_relaxed) - base);
  }

  // --- I/O thread (non-real-time) ---

  void start_thread() {
    stop_.store(false, std::memory_order_relaxed);
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    pthread_attr_setstacksize(&attr, kIoThreadStack);
    const int rc = pthread_create(
        &thread_, &attr,
        [](void* self) -> void* {
          static_cast<SerialJoystick*>(self)->io_loop();
          return nullptr;
        },
        this);
    pthread_attr_destroy(&attr);
    if (rc != 0) {
      close_device();
      throw ConfigError(std::string("cannot start the serial I/O thread: ") + std::strerror(rc));
    }
    pthread_setname_np(thread_, "serial_joystick");
    thread_running_ = true;
  }

  void stop_thread() noexcept {
    if (thread_running_) {
      stop_.store(true, std::memory_order_release);
      wake();
      pthread_join(thread_, nullptr);
      thread_running_ = false;
    }
    close_device();
  }

  void close_device() noexcept {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    if (wake_fd_ >= 0) ::close(wake_fd_);
    wake_fd_ = -1;
  }

  void wake() noexcept {
    if (wake_fd_ >= 0) {
      const std::uint64_t one = 1;
      [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
    }
  }

  void io_loop() noexcept {
    std::int64_t next_send = monotonic_ns();
    std::int64_t next_reopen = 0;
    while (!stop_.load(std::memory_order_acquire)) {
      std::int64_t now = monotonic_ns();
      if (fd_ < 0 && now >= next_reopen) {
        const char* what = "";
        fd_ = open_serial(device_, &what);
        next_reopen = now + kReopenIntervalNs;
        have_prev_ = false;
        splitter_.drop_partial();
        out_len_ = out_off_ = 0;
      }
      // Wait for data, writability of a partly written frame, the next send
      // or reopen time, or a wake-up from deactivate() / the destructor.
      const std::int64_t until = fd_ < 0 ? next_reopen : next_send;
      const std::int64_t wait = std::max<std::int64_t>(0, until - now);
      timespec ts{static_cast<time_t>(wait / 1'000'000'000), static_cast<long>(wait % 1'000'000'000)};
      pollfd fds[2] = {{wake_fd_, POLLIN, 0}, {fd_, 0, 0}};
      nfds_t nfds = 1;
      if (fd_ >= 0) {
        fds[1].events = static_cast<short>(POLLIN | (out_off_ < out_len_ ? POLLOUT : 0));
        nfds = 2;
      }
      const int rc = ::ppoll(fds, nfds, &ts, nullptr);
      if (rc < 0 && errno != EINTR) {
        io_errors_.fetch_add(1, std::memory_order_relaxed);
        continue;
      }
      if (fds[0].revents & POLLIN) {
        std::uint64_t v;
        [[maybe_unused]] const ssize_t n = ::read(wake_fd_, &v, sizeof v);
      }
      if (fd_ >= 0 && nfds == 2) {
        const short ev = fds[1].revents;
        const bool hangup = (ev & (POLLERR | POLLHUP | POLLNVAL)) != 0;
        bool eof = !(ev & POLLIN);
        if (ev & POLLIN) eof = read_device();
        if (fd_ >= 0 && hangup && eof) device_lost();
        if (fd_ >= 0 && (ev & POLLOUT)) write_pending();
      }
      now = monotonic_ns();
      if (fd_ >= 0 && now >= next_send) {
        next_send += send_period_ns_;
        if (next_send <= now) next_send = now + send_period_ns_;  // no catch-up burst
        send_feedback();
      }
    }
    // Leave the device without a torque applied (the firmware holds the last
    // setpoint it received).
    if (fd_ >= 0 && !last_sent_neutral_) {
      out_len_ = out_off_ = 0;
      last_sent_neutral_ = true;
      queue_frame(FeedbackFrame{}.counts);
      for (int i = 0; i < 10 && fd_ >= 0 && out_off_ < out_len_; ++i) {
        pollfd p{fd_, POLLOUT, 0};
        if (::poll(&p, 1, 10) > 0) write_pending();
      }
    }
  }

  // Reads until the queue is empty. Returns true at end of file (read 0),
  // false when the queue is merely empty (EAGAIN) or the device was lost.
  bool read_device() noexcept {
    char buf[512];
    for (;;) {
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n > 0) {
        const std::int64_t arrival = monotonic_ns();
        bool got = false;
        sj::DeviceFrame last;
        splitter_.feed(buf, static_cast<std::size_t>(n), [&](const sj::DeviceFrame& f) {
          last = f;
          got = true;
        });
        const sj::LineCounts& c = splitter_.counts();
        ok_.store(c.ok, std::memory_order_relaxed);
        malformed_.store(c.malformed, std::memory_order_relaxed);
        truncated_.store(c.truncated, std::memory_order_relaxed);
        out_of_range_.store(c.out_of_range, std::memory_order_relaxed);
        if (got) publish_frame(last, arrival);
        continue;
      }
      if (n == 0) return true;  // end of file: a hang-up when poll() says so
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) return false;
      device_lost();  // EIO: unplugged (or the pty master closed)
      return false;
    }
  }

  // Counts -> angles (see the header comment), rates by finite difference
  // between the last frames of successive reads.
  void publish_frame(const sj::DeviceFrame& d, std::int64_t arrival) noexcept {
    StickFrame& f = frames_.back();
    for (int j = 0; j < 4; ++j) {
      const int c = stick_channel_[static_cast<std::size_t>(j)];
      // angle_j = s_j (n_c - n0_c) k
      f.angle[j] = stick_sign_[j] * (d.counts[c] - centre_[c]) * stick_k_;
    }
    for (int j = 0; j < 2; ++j) {
      const int c = 4 + body_channel_[static_cast<std::size_t>(j)];
      // body_j = s_j (n_c - n0_c) k_imu
      f.angle[4 + j] = body_sign_[j] * (d.counts[c] - centre_[c]) * imu_k_;
    }
    const std::int64_t dt_ns = arrival - prev_arrival_;
    const bool differentiable = have_prev_ && dt_ns > 0 && dt_ns <= timeout_ns_;
    for (int j = 0; j < 4; ++j) {
      // rate_j = (angle_j - angle_j') / (t - t')
      f.rate[j] = differentiable ? (f.angle[j] - prev_angle_[j]) / (static_cast<double>(dt_ns) * 1e-9)
                                 : 0.0;
      prev_angle_[j] = f.angle[j];
    }
    have_prev_ = true;
    prev_arrival_ = arrival;
    f.arrival_ns = arrival;
    f.seq = ++seq_;
    frames_.publish();
  }

  void send_feedback() noexcept {
    if (out_off_ < out_len_) return;  // the previous frame is still being written
    feedback_.update();
    if (active_.load(std::memory_order_acquire)) {
      const auto& c = feedback_.front().counts;
      last_sent_neutral_ = c == FeedbackFrame{}.counts;
      queue_frame(c);
    } else if (!last_sent_neutral_) {
      last_sent_neutral_ = true;
      queue_frame(FeedbackFrame{}.counts);
    }
  }

  void queue_frame(const std::array<int, sj::kFeedbackFields>& counts) noexcept {
    out_len_ = sj::format_feedback_frame(counts, out_buf_);
    out_off_ = 0;
    write_pending();
  }

  // Writes what is left of the current frame; a frame is never interleaved
  // with another (the firmware has no resynchronisation but the next 'i').
  void write_pending() noexcept {
    while (out_off_ < out_len_) {
      const ssize_t n = ::write(fd_, out_buf_ + out_off_, out_len_ - out_off_);
      if (n > 0) {
        out_off_ += static_cast<std::size_t>(n);
        if (out_off_ == out_len_) sent_.fetch_add(1, std::memory_order_relaxed);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;  // POLLOUT resumes it
      device_lost();
      return;
    }
  }

  void device_lost() noexcept {
    io_errors_.fetch_add(1, std::memory_order_relaxed);
    ::close(fd_);
    fd_ = -1;  // reopened by io_loop() every kReopenIntervalNs
    out_len_ = out_off_ = 0;
  }

  // Parameters (written in configure(), read by both threads after the
  // thread start, which orders them).
  std::string device_;
  double stick_k_ = kDefaultStickRadPerCount;
  double imu_k_ = kDefaultImuRadPerCount;
  double torque_k_ = kDefaultTorquePerCount;
  double polarity_ = -1.0;
  std::array<double, 6> centre_{};
  std::array<int, 4> stick_channel_{};
  std::array<double, 4> stick_sign_{};
  std::array<int, 2> body_channel_{};
  std::array<double, 2> body_sign_{};
  std::int64_t timeout_ns_ = 100'000'000;
  std::int64_t send_period_ns_ = 20'000'000;

  // Ports.
  const HapticFeedback* feedback_in_ = nullptr;
  Sticks* sticks_ = nullptr;
  Scalar* link_lost_ = nullptr;
  Scalar* out_ok_ = nullptr;
  Scalar* out_malformed_ = nullptr;
  Scalar* out_truncated_ = nullptr;
  Scalar* out_range_ = nullptr;
  Scalar* out_sent_ = nullptr;
  Scalar* out_limited_ = nullptr;
  Scalar* out_io_errors_ = nullptr;

  // Hand-over between the threads.
  realtime::TripleBuffer<StickFrame> frames_;       // I/O thread -> step()
  realtime::TripleBuffer<FeedbackFrame> feedback_;  // step() -> I/O thread
  alignas(64) std::atomic<std::uint64_t> ok_{0};
  std::atomic<std::uint64_t> malformed_{0};
  std::atomic<std::uint64_t> truncated_{0};
  std::atomic<std::uint64_t> out_of_range_{0};
  std::atomic<std::uint64_t> sent_{0};
  std::atomic<std::uint64_t> io_errors_{0};
  std::atomic<bool> active_{false};
  std::atomic<bool> stop_{false};

  // step() side.
  std::uint64_t base_ok_ = 0, base_malformed_ = 0, base_truncated_ = 0, base_range_ = 0,
                base_sent_ = 0, base_io_errors_ = 0;
  std::uint64_t feedback_limited_ = 0;

  // I/O thread side.
  alignas(64) int fd_ = -1;
  int wake_fd_ = -1;
  pthread_t thread_{};
  bool thread_running_ = false;
  sj::LineSplitter splitter_;
  bool have_prev_ = false;
  std::int64_t prev_arrival_ = 0;
  double prev_angle_[4] = {};
  std::uint64_t seq_ = 0;
  char out_buf_[sj::kFeedbackFrameMax] = {};
  std::size_t out_len_ = 0;
  std::size_t out_off_ = 0;
  bool last_sent_neutral_ = true;
};

}  // namespace
}  // namespace omniexec::plugins

OMNIEXEC_REGISTER_TASK(omniexec::plugins::SerialJoystick, "serial_joystick", "driver", "1.0.0")
