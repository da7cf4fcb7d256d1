// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "monitor_types.hpp"

#include <charconv>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <map>

#include "omniexec/signals.hpp"
#include "omniexec_signals.h"
#include "ros2_msgs.h"

namespace omniexec::monitor {
namespace {

// Each cell is appended followed by ','; the caller drops the last comma.
void cell(std::string& out, double v) {
  char buf[32];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  out.append(buf, p);
  out += ',';
}
void cell(std::string& out, long long v) {
  out += std::to_string(v);
  out += ',';
}
void cell(std::string& out, const char* s) {
  out += s != nullptr ? s : "";
  out += ',';
}
void text(std::string& out, const char* fmt, double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, fmt, v);
  out += buf;
}
void vec(std::string& out, const char* name, std::initializer_list<double> v) {
  out += ' ';
  out += name;
  out += " [";
  bool first = true;
  for (double x : v) {
    if (!first) out += ' ';
    first = false;
    text(out, "%.6g", x);
  }
  out += ']';
}

const char* event_kind_name(long kind) {
  switch (kind) {
    case omniexec_dds_kEventStart: return "start";
    case omniexec_dds_kEventStop: return "stop";
    case omniexec_dds_kEventJoystickFailsafe: return "joystick_failsafe";
    case omniexec_dds_kEventJoystickResume: return "joystick_resume";
    default: return "unknown";
  }
}

// Native data types: {int64 tick; double t; the signal's doubles}, and for
// the stamped ones (Sticks, HapticFeedback) then {uint64 seq; int64 stamp_ns}.
MonitorType native(const char* name, const dds_topic_descriptor_t* desc, SignalType type,
                   bool stamped = false) {
  MonitorType m;
  m.name = name;
  m.desc = desc;
  m.columns = {"tick", "t"};
  for (const auto& f : signal_type_info(type).fields) {
    for (int i = 0; i < f.count; ++i) {
      char buf[8];
      m.columns.push_back(f.count == 1 ? std::string(f.name)
                                       : std::string(f.name) + "." + std::string(component_name(f, i, buf)));
    }
  }
  const std::size_t n = signal_type_info(type).doubles;
  if (stamped) {
    m.columns.push_back("seq");
    m.columns.push_back("stamp_ns");
  }
  // seq and stamp_ns follow the tick, t and the n doubles.
  auto stamp = [n](const void* s, std::uint64_t& seq, std::int64_t& ns) {
    const auto* b = static_cast<const unsigned char*>(s) + (2 + n) * sizeof(double);
    std::memcpy(&seq, b, sizeof seq);
    std::memcpy(&ns, b + sizeof seq, sizeof ns);
  };
  m.csv = [n, stamped, stamp](const void* s, std::string& out) {
    std::int64_t tick;
    std::memcpy(&tick, s, sizeof tick);
    cell(out, static_cast<long long>(tick));
    const double* d = static_cast<const double*>(s) + 1;
    for (std::size_t i = 0; i < 1 + n; ++i) cell(out, d[i]);
    if (stamped) {
      std::uint64_t seq = 0;
      std::int64_t ns = 0;
      stamp(s, seq, ns);
      cell(out, static_cast<long long>(seq));
      cell(out, static_cast<long long>(ns));
    }
  };
  m.echo = [type, stamped, stamp](const void* s, std::string& out) {
    std::int64_t tick;
    std::memcpy(&tick, s, sizeof tick);
    const double* d = static_cast<const double*>(s) + 1;
    out += "tick " + std::to_string(tick);
    text(out, " t %.6f", d[0]);
    for (const auto& f : signal_type_info(type).fields) {
      out += ' ';
      out += f.name;
      out += " [";
      for (int i = 0; i < f.count; ++i) {
        if (i) out += ' ';
        text(out, "%.6g", d[1 + f.offset + i]);
      }
      out += "] ";
      out += f.unit;
    }
    if (stamped) {
      std::uint64_t seq = 0;
      std::int64_t ns = 0;
      stamp(s, seq, ns);
      out += " seq " + std::to_string(seq) + " stamp_ns " + std::to_string(ns);
    }
  };
  return m;
}

// ROS 2 header: stamp_sec, stamp_nanosec, frame_id.
const std::vector<std::string> kHeaderColumns = {"stamp_sec", "stamp_nanosec", "frame_id"};
void header_csv(const std_msgs_msg_dds__Header_& h, std::string& out) {
  cell(out, static_cast<long long>(h.stamp.sec));
  cell(out, static_cast<long long>(h.stamp.nanosec));
  cell(out, h.frame_id);
}
void header_echo(const std_msgs_msg_dds__Header_& h, std::string& out) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "stamp %" PRId32 ".%09" PRIu32 " frame_id %s", h.stamp.sec, h.stamp.nanosec,
                h.frame_id != nullptr ? h.frame_id : "");
  out += buf;
}
std::vector<std::string> with_header(std::vector<std::string> cols) {
  cols.insert(cols.begin(), kHeaderColumns.begin(), kHeaderColumns.end());
  return cols;
}

std::map<std::string, MonitorType> make_types() {
  std::map<std::string, MonitorType> t;
  auto add = [&](MonitorType m) { t.emplace(m.name, std::move(m)); };
  add(native("omniexec::dds::State", &omniexec_dds_State_desc, SignalType::State));
  add(native("omniexec::dds::Reference", &omniexec_dds_Reference_desc, SignalType::Reference));
  add(native("omniexec::dds::Wrench", &omniexec_dds_Wrench_desc, SignalType::Wrench));
  add(native("omniexec::dds::ActuatorCommand", &omniexec_dds_ActuatorCommand_desc, SignalType::ActuatorCommand));
  add(native("omniexec::dds::ActuatorState", &omniexec_dds_ActuatorState_desc, SignalType::ActuatorState));
  add(native("omniexec::dds::Sticks", &omniexec_dds_Sticks_desc, SignalType::Sticks, true));
  add(native("omniexec::dds::HapticFeedback", &omniexec_dds_HapticFeedback_desc, SignalType::HapticFeedback,
             true));
  add(native("omniexec::dds::ServoLag", &omniexec_dds_ServoLag_desc, SignalType::ServoLag));
  add(native("omniexec::dds::AllocationStatus", &omniexec_dds_AllocationStatus_desc, SignalType::AllocationStatus));
  add(native("omniexec::dds::SupervisorStatus", &omniexec_dds_SupervisorStatus_desc, SignalType::SupervisorStatus));
  add(native("omniexec::dds::Imu", &omniexec_dds_Imu_desc, SignalType::Imu));
  add(native("omniexec::dds::PoseMeasurement", &omniexec_dds_PoseMeasurement_desc, SignalType::PoseMeasurement));
  add(native("omniexec::dds::EstimatorStatus", &omniexec_dds_EstimatorStatus_desc, SignalType::EstimatorStatus));
  add(native("omniexec::dds::Timing", &omniexec_dds_Timing_desc, SignalType::Timing));
  {
    MonitorType m;
    m.name = "omniexec::dds::RunEvent";
    m.desc = &omniexec_dds_RunEvent_desc;
    m.events = true;
    m.reliable = true;
    m.columns = {"kind", "tick", "t", "wall_ns", "status"};
    m.csv = [](const void* s, std::string& out) {
      const auto* e = static_cast<const omniexec_dds_RunEvent*>(s);
      cell(out, event_kind_name(e->kind));
      cell(out, static_cast<long long>(e->tick));
      cell(out, e->t);
      cell(out, static_cast<long long>(e->wall_ns));
      cell(out, static_cast<long long>(e->status));
    };
    m.echo = [](const void* s, std::string& out) {
      const auto* e = static_cast<const omniexec_dds_RunEvent*>(s);
      char buf[160];
      std::snprintf(buf, sizeof buf, "event %s tick %lld t %.6f status %d wall_ns %lld",
                    event_kind_name(e->kind), static_cast<long long>(e->tick), e->t,
                    static_cast<int>(e->status), static_cast<long long>(e->wall_ns));
      out += buf;
    };
    add(std::move(m));
  }
  {
    MonitorType m;
    m.name = "geometry_msgs::msg::dds_::PoseStamped_";
    m.desc = &geometry_msgs_msg_dds__PoseStamped__desc;
    m.reliable = true;
    m.columns = with_header({"position.x", "position.y", "position.z", "orientation.x", "orientation.y",
                             "orientation.z", "orientation.w"});
    m.csv = [](const void* v, std::string& out) {
      const auto* s = static_cast<const geometry_msgs_msg_dds__PoseStamped_*>(v);
      header_csv(s->header, out);
      const auto& p = s->pose;
      for (double x : {p.position.x, p.position.y, p.position.z, p.orientation.x, p.orientation.y, p.orientation.z,
                       p.orientation.w}) {
        cell(out, x);
      }
    };
    m.echo = [](const void* v, std::string& out) {
      const auto* s = static_cast<const geometry_msgs_msg_dds__PoseStamped_*>(v);
      header_echo(s->header, out);
      const auto& p = s->pose;
      vec(out, "position", {p.position.x, p.position.y, p.position.z});
      vec(out, "orientation(xyzw)", {p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w});
    };
    add(std::move(m));
  }
  {
    MonitorType m;
    m.name = "geometry_msgs::msg::dds_::TwistStamped_";
    m.desc = &geometry_msgs_msg_dds__TwistStamped__desc;
    m.reliable = true;
    m.columns = with_header({"linear.x", "linear.y", "linear.z", "angular.x", "angular.y", "angular.z"});
    m.csv = [](const void* v, std::string& out) {
      const auto* s = static_cast<const geometry_msgs_msg_dds__TwistStamped_*>(v);
      header_csv(s->header, out);
      const auto& w = s->twist;
      for (double x : {w.linear.x, w.linear.y, w.linear.z, w.angular.x, w.angular.y, w.angular.z}) cell(out, x);
    };
    m.echo = [](const void* v, std::string& out) {
      const auto* s = static_cast<const geometry_msgs_msg_dds__TwistStamped_*>(v);
      header_echo(s->header, out);
      vec(out, "linear", {s->twist.linear.x, s->twist.linear.y, s->twist.linear.z});
      vec(out, "angular", {s->twist.angular.x, s->twist.angular.y, s->twist.angular.z});
    };
    add(std::move(m));
  }
  {
    MonitorType m;
    m.name = "geometry_msgs::msg::dds_::WrenchStamped_";
    m.desc = &geometry_msgs_msg_dds__WrenchStamped__desc;
    m.reliable = true;
    m.columns = with_header({"force.x", "force.y", "force.z", "torque.x", "torque.y", "torque.z"});
    m.csv = [](const void* v, std::string& out) {
      const auto* s = static_cast<const geometry_msgs_msg_dds__WrenchStamped_*>(v);
      header_csv(s->header, out);
      const auto& w = s->wrench;
      for (double x : {w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z}) cell(out, x);
    };
    m.echo = [](const void* v, std::string& out) {
      const auto* s = static_cast<const geometry_msgs_msg_dds__WrenchStamped_*>(v);
      header_echo(s->header, out);
      vec(out, "force", {s->wrench.force.x, s->wrench.force.y, s->wrench.force.z});
      vec(out, "torque", {s->wrench.torque.x, s->wrench.torque.y, s->wrench.torque.z});
    };
    add(std::move(m));
  }
  {
    MonitorType m;
    m.name = "sensor_msgs::msg::dds_::Joy_";
    m.desc = &sensor_msgs_msg_dds__Joy__desc;
    m.reliable = true;
    m.columns = with_header({"axes", "buttons"});  // space-separated lists in one cell each
    auto list = [](const auto& seq, std::string& out) {
      for (std::uint32_t i = 0; i < seq._length; ++i) {
        if (i) out += ' ';
        text(out, "%.9g", static_cast<double>(seq._buffer[i]));
      }
    };
    m.csv = [list](const void* v, std::string& out) {
      const auto* s = static_cast<const sensor_msgs_msg_dds__Joy_*>(v);
      header_csv(s->header, out);
      list(s->axes, out);
      out += ',';
      list(s->buttons, out);
      out += ',';
    };
    m.echo = [list](const void* v, std::string& out) {
      const auto* s = static_cast<const sensor_msgs_msg_dds__Joy_*>(v);
      header_echo(s->header, out);
      out += " axes [";
      list(s->axes, out);
      out += "] buttons [";
      list(s->buttons, out);
      out += ']';
    };
    add(std::move(m));
  }
  {
    MonitorType m;
    m.name = "rosgraph_msgs::msg::dds_::Clock_";
    m.desc = &rosgraph_msgs_msg_dds__Clock__desc;
    m.reliable = true;
    m.columns = {"clock_sec", "clock_nanosec"};
    m.csv = [](const void* v, std::string& out) {
      const auto* s = static_cast<const rosgraph_msgs_msg_dds__Clock_*>(v);
      cell(out, static_cast<long long>(s->clock.sec));
      cell(out, static_cast<long long>(s->clock.nanosec));
    };
    m.echo = [](const void* v, std::string& out) {
      const auto* s = static_cast<const rosgraph_msgs_msg_dds__Clock_*>(v);
      char buf[64];
      std::snprintf(buf, sizeof buf, "clock %" PRId32 ".%09" PRIu32, s->clock.sec, s->clock.nanosec);
      out += buf;
    };
    add(std::move(m));
  }
  return t;
}

const std::map<std::string, MonitorType>& types() {
  static const std::map<std::string, MonitorType> t = make_types();
  return t;
}

}  // namespace

const MonitorType* find_type(const std::string& type_name) {
  const auto it = types().find(type_name);
  return it == types().end() ? nullptr : &it->second;
}

std::vector<std::string> known_type_names() {
  std::vector<std::string> out;
  for (const auto& [name, t] : types()) out.push_back(name);
  return out;
}

}  // namespace omniexec::monitor
