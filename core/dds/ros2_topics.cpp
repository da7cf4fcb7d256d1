// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "ros2_topics.hpp"

#include <cmath>
#include <cstring>
#include <utility>

#include "ros2_msgs.h"
#include "scenario.hpp"

namespace omniexec {
namespace {

constexpr const char* kPoseStamped = "geometry_msgs::msg::dds_::PoseStamped_";
constexpr const char* kTwistStamped = "geometry_msgs::msg::dds_::TwistStamped_";
constexpr const char* kWrenchStamped = "geometry_msgs::msg::dds_::WrenchStamped_";
constexpr const char* kJoy = "sensor_msgs::msg::dds_::Joy_";
constexpr const char* kClockTopic = "rt/clock";

// Joy layout (README.md): axes = left x, y, right x, y, body roll, pitch (rad);
// buttons = [valid].
constexpr std::uint32_t kJoyAxes = 6;
constexpr std::uint32_t kJoyButtons = 1;

const dds_topic_descriptor_t* descriptor_for(const std::string& type_name) {
  if (type_name == kPoseStamped) return &geometry_msgs_msg_dds__PoseStamped__desc;
  if (type_name == kTwistStamped) return &geometry_msgs_msg_dds__TwistStamped__desc;
  if (type_name == kWrenchStamped) return &geometry_msgs_msg_dds__WrenchStamped__desc;
  if (type_name == kJoy) return &sensor_msgs_msg_dds__Joy__desc;
  return nullptr;
}

// The C types hold `char*`; dds_write only reads it.
char* frame(const char* f) { return const_cast<char*>(f); }

void fill_header(std_msgs_msg_dds__Header_& h, double t, const char* frame_id) noexcept {
  ros2_stamp(t, h.stamp.sec, h.stamp.nanosec);
  h.frame_id = frame(frame_id);
}

void fill_pose(geometry_msgs_msg_dds__Pose_& p, const double* p_WB, const double* q_WB) noexcept {
  p.position = {p_WB[0], p_WB[1], p_WB[2]};
  // omniexec (w, x, y, z) -> ROS (x, y, z, w).
  p.orientation = {q_WB[1], q_WB[2], q_WB[3], q_WB[0]};
}

// v_B = R_WB^T v_W, with R_WB from the unit quaternion q_WB = (w, x, y, z).
void rotate_to_body(const double* q, const double* v_W, double* v_B) noexcept {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  for (int i = 0; i < 3; ++i) v_B[i] = R[0][i] * v_W[0] + R[1][i] * v_W[1] + R[2][i] * v_W[2];
}

}  // namespace

void ros2_stamp(double t, std::int32_t& sec, std::uint32_t& nanosec) noexcept {
  const long long ns = std::isfinite(t) && t > 0 ? std::llround(t * 1e9) : 0;
  sec = static_cast<std::int32_t>(ns / 1000000000LL);
  nanosec = static_cast<std::uint32_t>(ns % 1000000000LL);
}

std::vector<Ros2TopicName> ros2_topics_for(const std::string& key, SignalType type, const std::string& prefix) {
  const std::string root = "rt" + prefix;  // "/omniexec" -> "rt/omniexec"
  const std::string base = root + "/" + key;
  switch (type) {
    case SignalType::State: {
      // The vehicle state is the main topic: <prefix>/pose and <prefix>/twist.
      const std::string p = key == "state" ? root + "/" : base + "/";
      return {{p + "pose", kPoseStamped}, {p + "twist", kTwistStamped}};
    }
    case SignalType::Reference: return {{base, kPoseStamped}};
    case SignalType::Wrench: return {{base, kWrenchStamped}};
    case SignalType::Sticks: return {{base, kJoy}};
    default: return {};
  }
}

// ROS 2's default QoS profile (rmw_qos_profile_default): reliable, keep-last
// 10, volatile. Every ROS 2 subscription (default, sensor-data or clock
// profile) matches it. A keep-last writer in Cyclone never blocks on slow
// readers (the watermarks apply to keep-all); max_blocking_time bounds the rest.
static dds_qos_t* ros2_default_qos() {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(10));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  return qos;
}

Ros2Topics::Ros2Topics(dds_entity_t participant, Ros2Config config)
    : participant_(participant), config_(std::move(config)) {}

void Ros2Topics::add_clock(const std::string& where) {
  const dds_entity_t topic =
      dds_create_topic(participant_, &rosgraph_msgs_msg_dds__Clock__desc, kClockTopic, nullptr, nullptr);
  dds_entity_t writer = topic;
  if (topic > 0) {
    dds_qos_t* qos = ros2_default_qos();
    writer = dds_create_writer(participant_, topic, qos, nullptr);
    dds_delete_qos(qos);
  }
  if (writer < 0) {
    throw ScenarioError(where + ": dds.ros2.clock: cannot create the ROS 2 topic '" + std::string(kClockTopic) +
                        "': " + dds_strretcode(writer));
  }
  clock_writer_ = writer;
}

void Ros2Topics::write_clock(double t, dds_time_t source) noexcept {
  if (clock_writer_ == 0) return;
  clock_rows_.fetch_add(1, std::memory_order_relaxed);
  rosgraph_msgs_msg_dds__Clock_ c{};
  ros2_stamp(t, c.clock.sec, c.clock.nanosec);
  if (dds_write_ts(clock_writer_, &c, source) < 0) clock_errors_.fetch_add(1, std::memory_order_relaxed);
  else clock_written_.fetch_add(1, std::memory_order_relaxed);
}
Ros2Topics::~Ros2Topics() = default;

std::vector<Ros2TopicName> Ros2Names::claim(const std::string& key, SignalType type, const std::string& prefix,
                                             const std::string& where) {
  auto names = ros2_topics_for(key, type, prefix);
  for (const auto& n : names) {
    for (const auto& [topic, owner] : taken_) {
      if (topic == n.topic) {
        throw ScenarioError(where + ": dds.ros2: ROS 2 topic '" + n.topic + "' of dds.topics." + key +
                            " is already the mirror of dds.topics." + owner + "; rename one of them");
      }
    }
  }
  for (const auto& n : names) taken_.emplace_back(n.topic, key);
  return names;
}

Ros2Mirror* Ros2Topics::add(const std::string& key, SignalType type, const std::string& where) {
  const auto names = names_.claim(key, type, config_.prefix, where);
  if (names.empty()) return nullptr;
  dds_qos_t* qos = ros2_default_qos();
  auto mirror = std::make_unique<Ros2Mirror>();
  mirror->type_ = type;
  mirror->key_ = key;
  mirror->frames_ = &config_;
  for (const auto& n : names) {
    auto out = std::make_unique<Ros2Mirror::Out>();
    out->name = n;
    out->topic = dds_create_topic(participant_, descriptor_for(n.type), n.topic.c_str(), nullptr, nullptr);
    if (out->topic > 0) out->writer = dds_create_writer(participant_, out->topic, qos, nullptr);
    if (out->topic < 0 || out->writer < 0) {
      dds_delete_qos(qos);
      throw ScenarioError(where + ": dds.ros2: cannot create the ROS 2 topic '" + n.topic + "' (" + n.type +
                          "): " + dds_strretcode(out->topic < 0 ? out->topic : out->writer));
    }
    mirror->outs_.push_back(std::move(out));
  }
  dds_delete_qos(qos);
  mirrors_.push_back(std::move(mirror));
  return mirrors_.back().get();
}

bool Ros2Topics::matched(int readers) const {
  for (const auto& m : mirrors_) {
    for (const auto& o : m->outs_) {
      dds_publication_matched_status_t st{};
      if (dds_get_publication_matched_status(o->writer, &st) != DDS_RETCODE_OK ||
          st.current_count < static_cast<std::uint32_t>(readers)) {
        return false;
      }
    }
  }
  return true;
}

std::vector<DdsTopicStats> Ros2Topics::stats() const {
  std::vector<DdsTopicStats> out;
  for (const auto& m : mirrors_) {
    for (const auto& o : m->outs_) {
      DdsTopicStats s;
      s.topic = o->name.topic;
      s.signal = m->key_;
      s.pushed = m->rows_.load();
      s.written = o->written.load();
      s.write_errors = o->errors.load();
      out.push_back(s);
    }
  }
  if (clock_writer_ != 0) {
    DdsTopicStats s;
    s.topic = kClockTopic;
    s.signal = "t";
    s.pushed = clock_rows_.load();
    s.written = clock_written_.load();
    s.write_errors = clock_errors_.load();
    out.push_back(s);
  }
  return out;
}

void Ros2Mirror::put(Out& o, const void* sample, dds_time_t source) noexcept {
  if (dds_write_ts(o.writer, sample, source) < 0) o.errors.fetch_add(1, std::memory_order_relaxed);
  else o.written.fetch_add(1, std::memory_order_relaxed);
}

void Ros2Mirror::write(double t, const double* d, dds_time_t source) noexcept {
  rows_.fetch_add(1, std::memory_order_relaxed);
  switch (type_) {
    case SignalType::State: {
      State s;
      std::memcpy(static_cast<void*>(&s), d, sizeof s);
      geometry_msgs_msg_dds__PoseStamped_ pose{};
      fill_header(pose.header, t, frames_->world_frame.c_str());
      fill_pose(pose.pose, s.p_WB, s.q_WB);
      put(*outs_[0], &pose, source);
      // Twist expressed in B (nav_msgs/Odometry's convention for the body twist).
      geometry_msgs_msg_dds__TwistStamped_ tw{};
      fill_header(tw.header, t, frames_->body_frame.c_str());
      double v_B[3];
      rotate_to_body(s.q_WB, s.v_WB_W, v_B);
      tw.twist.linear = {v_B[0], v_B[1], v_B[2]};
      tw.twist.angular = {s.w_WB_B[0], s.w_WB_B[1], s.w_WB_B[2]};
      put(*outs_[1], &tw, source);
      break;
    }
    case SignalType::Reference: {
      Reference r;
      std::memcpy(static_cast<void*>(&r), d, sizeof r);
      geometry_msgs_msg_dds__PoseStamped_ pose{};
      fill_header(pose.header, t, frames_->world_frame.c_str());
      fill_pose(pose.pose, r.p_WB, r.q_WB);
      put(*outs_[0], &pose, source);
      break;
    }
    case SignalType::Wrench: {
      Wrench w;
      std::memcpy(static_cast<void*>(&w), d, sizeof w);
      geometry_msgs_msg_dds__WrenchStamped_ ws{};
      fill_header(ws.header, t, (w.frame == kWrenchInBody ? frames_->body_frame : frames_->world_frame).c_str());
      ws.wrench.force = {w.f[0], w.f[1], w.f[2]};
      ws.wrench.torque = {w.tau[0], w.tau[1], w.tau[2]};
      put(*outs_[0], &ws, source);
      break;
    }
    case SignalType::Sticks: {
      Sticks s;
      std::memcpy(static_cast<void*>(&s), d, sizeof s);
      float axes[kJoyAxes] = {static_cast<float>(s.left[0]),  static_cast<float>(s.left[1]),
                              static_cast<float>(s.right[0]), static_cast<float>(s.right[1]),
                              static_cast<float>(s.body[0]),  static_cast<float>(s.body[1])};
      std::int32_t buttons[kJoyButtons] = {s.valid != 0.0 ? 1 : 0};
      sensor_msgs_msg_dds__Joy_ joy{};
      fill_header(joy.header, t, frames_->joystick_frame.c_str());
      joy.axes._maximum = joy.axes._length = kJoyAxes;
      joy.axes._buffer = axes;
      joy.axes._release = false;
      joy.buttons._maximum = joy.buttons._length = kJoyButtons;
      joy.buttons._buffer = buttons;
      joy.buttons._release = false;
      put(*outs_[0], &joy, source);
      break;
    }
    default: break;
  }
}

}  // namespace omniexec
