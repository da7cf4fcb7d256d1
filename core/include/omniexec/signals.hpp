// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// The executive's signal types: fixed-size structs of doubles, declared once
// here. Every field states its unit and frame where it is declared (the field
// lists below are the single source: they generate both the C++ struct and
// the run-time field table used by the recorder, the scenario loader and the
// expression language).
//
// Frames (Drake monogram notation, see docs/architecture.md):
//   W  world, z up.          B  vehicle body, FLU (x forward, y left, z up).
//   C  joystick body.        L/R  left and right stick.
// Quaternions are (w, x, y, z), unit, Hamilton convention, q_WB maps vectors
// expressed in B to W.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <type_traits>

namespace omniexec {

/// Compile-time maximum number of rotors/servos carried by the actuator
/// signals. A vehicle uses the first `count` entries.
inline constexpr int kMaxActuators = 8;
/// Number of haptic stick axes (two sticks, x and y each).
inline constexpr int kStickAxes = 4;

// Field list macro arguments: (name, count, unit, frame, components, kind,
// nan, doc).
// count 1 declares a scalar `double name;`, count > 1 an array.
// components: comma separated component names, or "" for 0..n-1.
// kind (FieldKind): Value (a measured or commanded quantity), Quaternion (4
//   elements, unit, w first; starts as the identity), Enum (a code listed in
//   doc), Count (a whole number >= 0), Flag (0 or 1).
// nan: "" when a NaN or infinity in this field is a fault (the executive
//   stops the run on it: docs/timing.md "Non-finite values"), otherwise what
//   a NaN means ("not measured yet"); infinities are always a fault.

#define OMNIEXEC_STATE_FIELDS(F)                                                          \
  F(p_WB, 3, "m", "W", "x,y,z", Value, "", "position of body origin B in world W")                  \
  F(q_WB, 4, "1", "W", "w,x,y,z", Quaternion, "", "orientation of B in W, unit quaternion")         \
  F(v_WB_W, 3, "m/s", "W", "x,y,z", Value, "", "translational velocity of B in W, expressed in W")  \
  F(w_WB_B, 3, "rad/s", "B", "x,y,z", Value, "", "angular velocity of B in W, expressed in B")

#define OMNIEXEC_REFERENCE_FIELDS(F)                                                      \
  F(p_WB, 3, "m", "W", "x,y,z", Value, "", "reference position of B in W")                          \
  F(q_WB, 4, "1", "W", "w,x,y,z", Quaternion, "", "reference orientation of B in W, unit quaternion") \
  F(v_WB_W, 3, "m/s", "W", "x,y,z", Value, "", "reference velocity of B, expressed in W")           \
  F(w_WB_B, 3, "rad/s", "B", "x,y,z", Value, "", "reference angular velocity, expressed in ref. B") \
  F(a_WB_W, 3, "m/s^2", "W", "x,y,z", Value, "", "feed-forward acceleration of B, expressed in W")

#define OMNIEXEC_WRENCH_FIELDS(F)                                                         \
  F(f, 3, "N", "frame", "x,y,z", Value, "", "force, expressed in `frame`")                          \
  F(tau, 3, "N m", "frame", "x,y,z", Value, "", "torque about the body origin, expressed in `frame`") \
  F(frame, 1, "enum", "-", "", Enum, "", "expressed-in frame: 0 = W (world), 1 = B (body)")

#define OMNIEXEC_ACTUATOR_COMMAND_FIELDS(F)                                               \
  F(omega, kMaxActuators, "rad/s", "M_i", "", Value, "", "commanded rotor speed, rotor i")          \
  F(alpha, kMaxActuators, "rad", "M_i", "", Value, "", "commanded tilt (servo) angle about arm i")  \
  F(count, 1, "1", "-", "", Count, "", "number of actuators in use")                                \
  F(saturated, 1, "1", "-", "", Flag, "", "1 when this command was clipped to actuator limits")     \
  F(unreachable_count, 1, "1", "-", "", Count, "", "commands clipped since start (cumulative)")

#define OMNIEXEC_ACTUATOR_STATE_FIELDS(F)                                                 \
  F(omega, kMaxActuators, "rad/s", "M_i", "", Value, "", "actual rotor speed, rotor i")             \
  F(alpha, kMaxActuators, "rad", "M_i", "", Value, "", "actual tilt (servo) angle about arm i")     \
  F(count, 1, "1", "-", "", Count, "", "number of actuators in use")

#define OMNIEXEC_STICKS_FIELDS(F)                                                         \
  F(left, 2, "rad", "L", "x,y", Value, "", "left stick deflection about its x and y axes")          \
  F(right, 2, "rad", "R", "x,y", Value, "", "right stick deflection about its x and y axes")        \
  F(body, 2, "rad", "C", "roll,pitch", Value, "", "joystick body roll and pitch")                   \
  F(rate, 4, "rad/s", "L/R", "lx,ly,rx,ry", Value, "", "stick angular velocities")                  \
  F(valid, 1, "1", "-", "", Flag, "", "1 when the sticks are live, 0 in failsafe")

#define OMNIEXEC_HAPTIC_FEEDBACK_FIELDS(F)                                                \
  F(tau, kStickAxes, "N m", "L/R", "lx,ly,rx,ry", Value, "", "feedback torque on each stick axis")

#define OMNIEXEC_TIMING_FIELDS(F)                                                         \
  F(tick_compute, 1, "s", "-", "", Value, "", "compute time of the last tick")                      \
  F(wakeup_latency, 1, "s", "-", "", Value, "", "actual wake-up minus release time, last tick")     \
  F(deadline_misses, 1, "1", "-", "", Count, "", "deadline misses since start")

#define OMNIEXEC_SERVO_LAG_FIELDS(F)                                                      \
  F(dead_time, kMaxActuators, "s", "-", "", Value, "not measured yet", "estimated dead time, servo i") \
  F(time_constant, kMaxActuators, "s", "-", "", Value, "not measured yet", "estimated first-order time constant") \
  F(count, 1, "1", "-", "", Count, "", "number of servos measured")

#define OMNIEXEC_SCALAR_FIELDS(F) F(value, 1, "1", "-", "", Value, "", "a dimensionless scalar")

#define OMNIEXEC_ALLOCATION_STATUS_FIELDS(F)                                              \
  F(rotor_limit, kMaxActuators, "enum", "-", "", Enum, "", "rotor i: -1 at omega_min, 0 free, 1 at omega_max") \
  F(tilt_limit, kMaxActuators, "enum", "-", "", Enum, "", "tilt i: -2 / 2 at the low / high end of its rate window, -1 / 1 at alpha_min / alpha_max, 0 free") \
  F(count, 1, "1", "-", "", Count, "", "number of actuators in use")                                \
  F(saturated, 1, "1", "-", "", Flag, "", "1 when a limit holds and the requested wrench is not made") \
  F(saturated_count, 1, "1", "-", "", Count, "", "steps saturated since start (cumulative)")        \
  F(iterations, 1, "1", "-", "", Count, "", "solver iterations of this step")

// The list of all signal types: (CppName, yaml_name, FIELDS macro).
#define OMNIEXEC_SUPERVISOR_STATUS_FIELDS(F)                                              \
  F(mode, 1, "enum", "-", "", Enum, "", "0 free flight, 1 contact, 2 hold, 3 land, 4 disarm")       \
  F(reason, 1, "enum", "-", "", Enum, "", "cause of the last transition: 0 start, 1 fault, 2 saturation, 3 unallocated, 4 link, 5 contact, 6 estimator, 7 touchdown, 8 recovered, 9 hold timeout, 10 released") \
  F(transitions, 1, "1", "-", "", Count, "", "mode transitions since start (cumulative)")           \
  F(faults, 1, "1", "-", "", Count, "", "task steps with a non-finite output handed to it (cumulative)") \
  F(time_in_mode, 1, "s", "-", "", Value, "", "time since the last transition")                    \
  F(contact_force, 1, "N", "-", "", Value, "", "estimated force against the contact (along its normal), 0 without") \
  F(push_offset, 1, "m", "-", "", Value, "", "how far the reference is held back from the surface by the force limit") \
  F(armed, 1, "1", "-", "", Flag, "", "1 armed, 0 disarmed (rotors stopped)")

#define OMNIEXEC_IMU_FIELDS(F)                                                            \
  F(gyro, 3, "rad/s", "B", "x,y,z", Value, "", "measured angular velocity of B in W, expressed in B") \
  F(accel, 3, "m/s^2", "B", "x,y,z", Value, "", "measured specific force (acceleration minus gravity), in B") \
  F(stamp, 1, "s", "-", "", Value, "", "simulated time the sample was taken")                      \
  F(seq, 1, "1", "-", "", Count, "", "samples since start")

#define OMNIEXEC_POSE_MEASUREMENT_FIELDS(F)                                               \
  F(p_WB, 3, "m", "W", "x,y,z", Value, "", "measured position of B in W")                         \
  F(q_WB, 4, "1", "W", "w,x,y,z", Quaternion, "", "measured orientation of B in W, unit quaternion") \
  F(stamp, 1, "s", "-", "", Value, "", "simulated time the pose was measured (before the latency)") \
  F(seq, 1, "1", "-", "", Count, "", "poses delivered since start (a new one when it changes)")   \
  F(valid, 1, "1", "-", "", Flag, "", "1 once a pose was delivered")

#define OMNIEXEC_ESTIMATOR_STATUS_FIELDS(F)                                               \
  F(p_std, 3, "m", "W", "x,y,z", Value, "", "standard deviation of the position estimate")         \
  F(v_std, 3, "m/s", "W", "x,y,z", Value, "", "standard deviation of the velocity estimate")       \
  F(att_std, 3, "rad", "B", "x,y,z", Value, "", "standard deviation of the attitude error")         \
  F(gyro_bias, 3, "rad/s", "B", "x,y,z", Value, "", "estimated gyro bias")                         \
  F(accel_bias, 3, "m/s^2", "B", "x,y,z", Value, "", "estimated accelerometer bias")               \
  F(nis, 1, "1", "-", "", Value, "", "normalised innovation squared of the last pose fused (6 dof)") \
  F(fused, 1, "1", "-", "", Count, "", "poses fused since start")                                  \
  F(rejected, 1, "1", "-", "", Count, "", "poses refused (too old, non-finite, innovation gate)")

#define OMNIEXEC_SIGNAL_TYPES(X)                                   \
  X(State, "state", OMNIEXEC_STATE_FIELDS)                         \
  X(Reference, "reference", OMNIEXEC_REFERENCE_FIELDS)             \
  X(Wrench, "wrench", OMNIEXEC_WRENCH_FIELDS)                      \
  X(ActuatorCommand, "actuator_command", OMNIEXEC_ACTUATOR_COMMAND_FIELDS) \
  X(ActuatorState, "actuator_state", OMNIEXEC_ACTUATOR_STATE_FIELDS) \
  X(Sticks, "sticks", OMNIEXEC_STICKS_FIELDS)                      \
  X(HapticFeedback, "haptic_feedback", OMNIEXEC_HAPTIC_FEEDBACK_FIELDS) \
  X(Timing, "timing", OMNIEXEC_TIMING_FIELDS)                      \
  X(ServoLag, "servo_lag", OMNIEXEC_SERVO_LAG_FIELDS)              \
  X(Scalar, "scalar", OMNIEXEC_SCALAR_FIELDS)                      \
  X(AllocationStatus, "allocation_status", OMNIEXEC_ALLOCATION_STATUS_FIELDS) \
  X(SupervisorStatus, "supervisor_status", OMNIEXEC_SUPERVISOR_STATUS_FIELDS) \
  X(Imu, "imu", OMNIEXEC_IMU_FIELDS)                               \
  X(PoseMeasurement, "pose_measurement", OMNIEXEC_POSE_MEASUREMENT_FIELDS) \
  X(EstimatorStatus, "estimator_status", OMNIEXEC_ESTIMATOR_STATUS_FIELDS)

namespace detail {
template <int N>
struct FieldStorage {
  using type = double[N];
};
template <>
struct FieldStorage<1> {
  using type = double;
};
}  // namespace detail

#define OMNIEXEC_DECLARE_FIELD(name, n, unit, frame, comps, kind, nan, doc) \
  typename ::omniexec::detail::FieldStorage<(n)>::type name{};
#define OMNIEXEC_DECLARE_SIGNAL(Cpp, yaml, FIELDS) \
  struct Cpp {                                     \
    FIELDS(OMNIEXEC_DECLARE_FIELD)                 \
  };
OMNIEXEC_SIGNAL_TYPES(OMNIEXEC_DECLARE_SIGNAL)
#undef OMNIEXEC_DECLARE_SIGNAL
#undef OMNIEXEC_DECLARE_FIELD

/// The codes of Wrench::frame (an Enum field): the frame a wrench is
/// expressed in. Any other value is not a wrench (treat it as no input).
inline constexpr double kWrenchInWorld = 0.0;  ///< W
inline constexpr double kWrenchInBody = 1.0;   ///< B
constexpr bool valid_wrench_frame(double code) noexcept { return code == kWrenchInWorld || code == kWrenchInBody; }

/// Run-time identity of a signal type.
enum class SignalType : std::uint8_t {
#define OMNIEXEC_ENUM_ENTRY(Cpp, yaml, FIELDS) Cpp,
  OMNIEXEC_SIGNAL_TYPES(OMNIEXEC_ENUM_ENTRY)
#undef OMNIEXEC_ENUM_ENTRY
      kCount
};

template <class T>
struct SignalTraits;  // maps a signal struct to its SignalType
#define OMNIEXEC_TRAITS_ENTRY(Cpp, yaml, FIELDS)                      \
  template <>                                                         \
  struct SignalTraits<Cpp> {                                          \
    static constexpr SignalType type = SignalType::Cpp;               \
  };                                                                  \
  static_assert(std::is_standard_layout_v<Cpp> && std::is_trivially_copyable_v<Cpp>); \
  static_assert(sizeof(Cpp) % sizeof(double) == 0);
OMNIEXEC_SIGNAL_TYPES(OMNIEXEC_TRAITS_ENTRY)
#undef OMNIEXEC_TRAITS_ENTRY

/// What a field holds (see the field list macro arguments above).
enum class FieldKind : std::uint8_t { Value, Quaternion, Enum, Count, Flag };

/// One field of a signal type, as the run-time table describes it.
struct FieldInfo {
  const char* name;        ///< C++ member name, e.g. "p_WB"
  std::uint16_t offset;    ///< offset in doubles from the start of the struct
  std::uint16_t count;     ///< number of doubles (1 = scalar)
  const char* unit;        ///< SI unit ("1" dimensionless, "enum" for codes)
  const char* frame;       ///< expressed-in frame letter, "-" when none
  const char* components;  ///< comma separated component names or ""
  const char* doc;         ///< one-line description
  FieldKind kind;          ///< what the field holds
  const char* nan;         ///< what a NaN means, "" when a NaN is a fault
};

/// The run-time description of a signal type.
struct SignalTypeInfo {
  SignalType type;
  const char* name;     ///< YAML/type name, e.g. "state"
  std::size_t doubles;  ///< size in doubles
  std::span<const FieldInfo> fields;
  const char* cpp_name;  ///< C++ struct name, e.g. "State" (also the DDS type's name)
};

/// Table entry for `type`. Never fails for a valid enum value.
const SignalTypeInfo& signal_type_info(SignalType type) noexcept;
/// Look a type up by its YAML name; nullptr when unknown.
const SignalTypeInfo* find_signal_type(std::string_view name) noexcept;
/// All signal types, in declaration order.
std::span<const SignalTypeInfo> all_signal_types() noexcept;
/// Find a field by name; nullptr when unknown.
const FieldInfo* find_field(const SignalTypeInfo& type, std::string_view field) noexcept;
/// Name of component `i` of a field ("x", "w", or the index as text).
std::string_view component_name(const FieldInfo& field, int i, char (&buf)[8]) noexcept;

namespace detail {
constexpr std::uint32_t fnv1a(std::uint32_t h, const char* s) {
  for (; *s != '\0'; ++s) h = (h ^ static_cast<unsigned char>(*s)) * 16777619u;
  return (h ^ 0xffu) * 16777619u;
}
}  // namespace detail

/// A value identifying the layout of all signal types (every type's name,
/// and every field's name, element count, kind and whether it may be NaN, in
/// order); part of the plugin ABI check, so a plugin built against other
/// signal definitions is refused.
constexpr std::uint32_t signal_layout_hash() {
  std::uint32_t h = 2166136261u;
#define OMNIEXEC_HASH_FIELD(name, n, unit, frame, comps, kind, nan, doc)       \
  h = detail::fnv1a(h, #name);                                                \
  h = (h ^ static_cast<std::uint32_t>(n)) * 16777619u;                        \
  h = (h ^ static_cast<std::uint32_t>(FieldKind::kind)) * 16777619u;          \
  h = (h ^ static_cast<std::uint32_t>(sizeof(nan) > 1 ? 1u : 0u)) * 16777619u;
#define OMNIEXEC_HASH_ENTRY(Cpp, yaml, FIELDS) \
  h = detail::fnv1a(h, #Cpp);                  \
  FIELDS(OMNIEXEC_HASH_FIELD)
  OMNIEXEC_SIGNAL_TYPES(OMNIEXEC_HASH_ENTRY)
#undef OMNIEXEC_HASH_ENTRY
#undef OMNIEXEC_HASH_FIELD
  return h;
}

}  // namespace omniexec
