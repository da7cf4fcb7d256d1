// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// ROS 2 mirrors of the bridge's topics (`dds.ros2: true`; README.md in this
// folder). A mirror turns one fixed-size row that the bridge already queued
// for a native topic ({tick, t, signal doubles...}) into ROS 2 messages
// (types in ros2_msgs.idl) and writes them on topics named as ROS 2 names
// them ("rt/" + the ROS topic). It runs on the bridge's writer thread only:
// the tick side is unchanged.
//
//   native topic (signal type)     ROS 2 topic (P = dds.ros2.prefix, default /omniexec)
//   omniexec/state (state)         rt P/pose            geometry_msgs/PoseStamped  (frame "world")
//                                  rt P/twist           geometry_msgs/TwistStamped (frame "base_link")
//   omniexec/K (state, K != state) rt P/K/pose, rt P/K/twist
//   omniexec/K (reference)         rt P/K               geometry_msgs/PoseStamped  (frame "world")
//   omniexec/K (wrench)            rt P/K               geometry_msgs/WrenchStamped ("world" or "base_link")
//   omniexec/K (sticks)            rt P/K               sensor_msgs/Joy            (frame "joystick")
// (frame ids: dds.ros2.frames)
// Other signal types (actuator command/state, timing, ...) have no mirror.
// With dds.ros2.clock also rt/clock (rosgraph_msgs/Clock): t_k once per row.
//
// Conversions (writer thread): quaternion (w, x, y, z) -> ROS (x, y, z, w);
// twist expressed in B: linear = R_WB^T v_WB_W, angular = w_WB_B; stamp =
// simulated time t_k. No frame convention changes: W is z up and B is FLU,
// which is what ROS (REP 103) uses.
#pragma once

#include <dds/dds.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dds_bridge.hpp"
#include "omniexec/signals.hpp"

namespace omniexec {

/// The default ROS name prefix of the mirrors (dds.ros2.prefix); the
/// default frame ids are Ros2Config's: "world" (W, z up: ENU-like, REP 103),
/// "base_link" (B, FLU), "joystick" (the joystick's body).
inline constexpr const char* kRos2DefaultPrefix = "/omniexec";

/// One ROS 2 topic a mirror writes: DDS topic name and DDS type name.
struct Ros2TopicName {
  std::string topic;  ///< e.g. "rt/omniexec/pose"
  std::string type;   ///< e.g. "geometry_msgs::msg::dds_::PoseStamped_"
};

/// The ROS 2 topics for the native topic `omniexec/<key>` of signal type
/// `type` under the ROS name prefix `prefix` (e.g. "/omniexec" -> DDS topic
/// "rt/omniexec/pose"); empty when the type has no ROS 2 mapping.
std::vector<Ros2TopicName> ros2_topics_for(const std::string& key, SignalType type,
                                           const std::string& prefix = kRos2DefaultPrefix);

/// The ROS 2 names the mirrors of one bridge take, by the native topic key
/// that takes each: the one rule against two mirrors sharing a ROS 2 name
/// (e.g. a reference topic keyed `pose` next to `state`). Used by
/// Ros2Topics::add() and by the bridge's load-time checks (dds_check(),
/// `omniexec check`), which need no DDS entity for it.
class Ros2Names {
 public:
  /// Take the names of the mirror of `omniexec/<key>` (signal type `type`,
  /// ROS name prefix `prefix`) and return them (empty: no mapping). Throws
  /// ScenarioError (`where` names the scenario place) when one is taken.
  std::vector<Ros2TopicName> claim(const std::string& key, SignalType type, const std::string& prefix,
                                   const std::string& where);

 private:
  std::vector<std::pair<std::string, std::string>> taken_;  // ROS 2 DDS topic name, key
};

/// Simulated time t (s, >= 0) as builtin_interfaces/Time (sec, nanosec),
/// rounded to the nearest nanosecond.
void ros2_stamp(double t, std::int32_t& sec, std::uint32_t& nanosec) noexcept;

class Ros2Mirror;

/// All mirrors of one bridge. Configure side: construct, add(); writer thread:
/// Ros2Mirror::write(). The entities belong to the participant (deleted with it).
class Ros2Topics {
 public:
  /// `config`: prefix and frame ids (dds.ros2; its enabled and clock are the bridge's to act on).
  explicit Ros2Topics(dds_entity_t participant, Ros2Config config = {});
  ~Ros2Topics();
  Ros2Topics(const Ros2Topics&) = delete;
  Ros2Topics& operator=(const Ros2Topics&) = delete;

  /// Create the ROS 2 topics and writers mirroring native topic `omniexec/<key>`
  /// of signal type `type` (`where` names it in errors). Returns nullptr when
  /// the type has no mapping. Throws ScenarioError when a ROS 2 topic name is
  /// already taken by another mirror or an entity cannot be created.
  Ros2Mirror* add(const std::string& key, SignalType type, const std::string& where);

  /// dds.ros2.clock: create the writer of rt/clock (rosgraph_msgs/Clock,
  /// the simulated time, for ROS 2 nodes with use_sim_time). Throws ScenarioError.
  void add_clock(const std::string& where);
  /// Writer thread: publish t (s, simulated) on rt/clock, if added. noexcept.
  void write_clock(double t, dds_time_t source) noexcept;

  /// True when every mirror writer has at least `readers` matched readers
  /// (rt/clock is not waited for: a ROS 2 graph without use_sim_time never reads it).
  bool matched(int readers) const;
  /// Per ROS 2 writer: pushed = rows handed to the mirror, written, write_errors.
  std::vector<DdsTopicStats> stats() const;

 private:
  dds_entity_t participant_;
  Ros2Config config_;  // the mirrors' frame ids point into it
  Ros2Names names_;
  std::vector<std::unique_ptr<Ros2Mirror>> mirrors_;
  dds_entity_t clock_writer_ = 0;  // rt/clock, or 0
  std::atomic<std::uint64_t> clock_rows_{0}, clock_written_{0}, clock_errors_{0};
};

/// The mirror of one native topic: one or two ROS 2 writers.
class Ros2Mirror {
 public:
  /// Writer thread (not real-time): convert the signal's doubles `d` (the
  /// bus slot verbatim, signals.hpp layout) of the tick at simulated time `t`
  /// and write them with DDS source timestamp `source` (CLOCK_REALTIME ns).
  /// noexcept; errors are counted. No allocation (strings and sequences
  /// point into storage owned by the mirror).
  void write(double t, const double* d, dds_time_t source) noexcept;

 private:
  friend class Ros2Topics;
  struct Out {
    Ros2TopicName name;
    dds_entity_t topic = 0;
    dds_entity_t writer = 0;
    std::atomic<std::uint64_t> written{0}, errors{0};
  };
  SignalType type_{};
  std::string key_;
  const Ros2Config* frames_ = nullptr;  // frame ids (owned by Ros2Topics)
  std::vector<std::unique_ptr<Out>> outs_;
  std::atomic<std::uint64_t> rows_{0};
  void put(Out& o, const void* sample, dds_time_t source) noexcept;
};

}  // namespace omniexec
