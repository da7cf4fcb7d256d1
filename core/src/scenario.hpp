// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The scenario as plain typed data: what load_scenario() makes of a scenario
// file and its --set overrides, after every structural check. Each value
// that a later check may refuse carries its Source (file:line:column or the
// override, and its key path), so the executive reports errors at the right
// place without knowing YAML. The format is documented in docs/scenarios.md.
// Non-real-time.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "config_node.hpp"
#include "omniexec/signals.hpp"

namespace omniexec {

/// A value and where it was given.
template <class T>
struct Located {
  T value{};
  Source src;
};

struct PluginConfig {
  std::string instance;  ///< "plant" or the task's name
  std::string plugin;
  double rate_hz = 0;    ///< tasks: own rate; plant: base rate
  ConfigNode params;     ///< the `params` map as written (null when none); its key e.g. "tasks.controller.params"
  std::map<std::string, Located<std::string>> remap;  ///< port -> signal
  /// Input ports that read the previous tick's value of their signal (a unit
  /// delay): they do not order the tasks, so they may close a loop.
  std::vector<Located<std::string>> delayed;
  Source src;         ///< the entry, e.g. "tasks.controller"
  Source plugin_src;  ///< its plugin name
  Source rate_src;    ///< its rate
};

/// A value for part of a signal: field `field`, components [first, first+n).
struct FieldAssignment {
  std::string signal;
  std::string field;
  int first = 0;
  std::vector<double> values;  ///< finite
  Source src;
};

struct SignalDecl {
  std::string name;
  SignalType type;
  std::vector<FieldAssignment> init;
  Source src;
};

struct TimelineEvent {
  enum class Kind { kSet, kParam, kSwap };
  Kind kind = Kind::kSet;
  double at = 0;        ///< s
  double duration = 0;  ///< s, > 0 for a pulse (values restored afterwards)
  std::vector<FieldAssignment> sets;
  std::string target;   ///< kParam: task name or "plant"; kSwap: task name
  std::size_t swap = 0; ///< kSwap: index into Scenario::swaps
  std::string param;
  double value = 0;
  Source src;           ///< the event, e.g. "timeline[2]"
  Source param_src;     ///< kParam: its `param` map
};

/// The statistic an expectation or metric takes of its samples.
enum class Stat : std::uint8_t {
  kFinal, kMax, kMin, kMean, kRms, kMaxAbs, kSettlingTime,   // of an expression, over a window
  kP50, kP99, kP999, kTimingMax, kTimingMean, kCount,         // of a timing histogram or counter
};
/// The name a scenario uses ("final", ..., "p99.9", "max", "count").
const char* to_string(Stat stat) noexcept;

/// What a timing expectation reads from the run's accounting.
enum class TimingSource : std::uint8_t { kNone, kWakeup, kTick, kPlant, kTask, kDeadlineMisses, kSkippedReleases };

struct ExpectationConfig {
  std::string name;
  std::string metric;  ///< expression text ("" for a timing expectation)
  /// Timing expectation: "wakeup", "tick", "plant", a task name,
  /// "deadline_misses" or "skipped_releases"; evaluated at the end of the
  /// run from the timing accounting (stat p50|p99|p99.9|max|mean|count;
  /// durations in s).
  std::string timing;
  TimingSource timing_source = TimingSource::kNone;  ///< kTask: the task named `timing`
  Stat stat = Stat::kFinal;
  double band = 0;     ///< settling_time only: |value| <= band is settled (metric units)
  double t0 = 0;
  double t1 = 0;       ///< window, s; default the whole run
  enum class Bound { kNone, kBelow, kAbove } bound = Bound::kNone;
  double limit = 0;
  Source src;          ///< the entry, e.g. "expect[2]"
  Source metric_src;   ///< its metric (or timing)
};

struct RecordConfig {
  double rate_hz = 0;  ///< 0 = base rate
  std::vector<Located<std::string>> signals;  ///< empty = all
  bool enabled = true;
  Source src;
  Source rate_src;
};

/// A named expression evaluated every tick and recorded as the log column
/// "derived.<name> [unit]"; metrics and expectations may use derived.<name>.
struct DerivedConfig {
  std::string name;
  std::string expr;
  std::string unit = "-";
  Source src;
};

/// A stop condition (`stop_if:`): an expression over signals, t and derived
/// values, evaluated every tick from `after` on; the first tick at which one
/// is true (nonzero) ends the run there: it fails (exit 1), naming the
/// condition, the value of its subject and the time.
struct StopCondition {
  std::string name;
  std::string when;   ///< the condition, e.g. "abs(roll(state.q_WB)) > 1.2"
  double after = 0;   ///< s: not evaluated before
  Source src;         ///< the entry, e.g. "stop_if[0]"
  Source when_src;    ///< its condition
};

/// A table of metric (or expectation) values written after the run as
/// OUT/<name>.csv and OUT/<name>.md: cell (row, column) is the measured value
/// of the metric named by `cell` with {row} and {column} replaced.
struct TableConfig {
  std::string name;
  std::string title;
  std::vector<std::string> rows;
  std::vector<std::string> columns;
  std::string cell;
  std::string format = "%.4g";
  Source src;
};

/// A plot of log columns against t written after the run as
/// OUT/plots/<name>.png (gnuplot).
struct PlotConfig {
  struct Series {
    std::string column;  ///< log column name without the unit, e.g. state.p_WB.x
    std::string style = "solid";  ///< solid | dotted | dashed | points
    std::string label;
    Source column_src;
  };
  std::string name;
  std::string title;
  std::string ylabel;
  double t0 = 0, t1 = 0;  ///< window [s]; t1 = 0: the whole run
  std::vector<Series> series;
  Source src;
};

/// One DDS topic: `dds.topics.<name>: {signal: <bus signal>, rate: Hz}`.
/// signal "timing" is the executive's own tick accounting.
struct DdsTopicConfig {
  std::string name;    ///< topic key; the DDS topic is "omniexec/<name>"
  std::string signal;  ///< bus signal name, or "timing"
  double rate_hz = 0;  ///< publish rate, divides the base rate; 0 = base rate
  bool required = true;  ///< false for the defaults (skipped when the signal is absent)
  std::string key;     ///< e.g. "dds.topics.state"
  std::string where;
};

/// `dds.ros2`: `true`, or a map (core/dds/README.md, "ROS 2 compatibility").
struct Ros2Config {
  bool enabled = false;                  ///< publish the ROS 2 mirrors
  bool clock = false;                    ///< also rt/clock (rosgraph_msgs/Clock, simulated time)
  std::string prefix = "/omniexec";      ///< ROS name prefix of the mirrors: <prefix>/pose, <prefix>/<key>
  std::string world_frame = "world";     ///< header.frame_id of W
  std::string body_frame = "base_link";  ///< header.frame_id of B
  std::string joystick_frame = "joystick";  ///< header.frame_id of the joystick (Joy)
};

/// The `dds:` section (core/dds/README.md). Only read by the DDS bridge.
struct DdsConfig {
  bool enabled = false;
  std::int64_t domain = 0;       ///< DDS domain id, 0..230
  std::vector<DdsTopicConfig> topics;  ///< sorted by name
  std::string config;            ///< Cyclone XML file (resolved path) or ""
  std::int64_t wait_for_readers = 0;  ///< before the first tick, wait for this many readers per topic
  double wait_timeout_s = 10;    ///< ... at most this long (then run anyway, with a warning)
  Ros2Config ros2;               ///< ROS 2 mirrors (rt/omniexec/..., core/dds/ros2_topics.hpp)
  std::string vehicle_id;        ///< topics under omniexec/<id>/ ("": omniexec/<key>; omniexec/dds_pairing.hpp)
  std::string where;
};

/// The clock a run goes by (docs/timing.md, "The clocks").
enum class ClockKind : std::uint8_t { kSim, kRealtime, kScaled };
/// "sim", "realtime" or "scaled".
const char* to_string(ClockKind clock) noexcept;

struct RealtimeConfig {
  int priority = 80;          ///< SCHED_FIFO priority, 1..99
  int cpu = -1;               ///< CPU to pin the tick thread to, -1 none
  bool lock_memory = true;
  double prefault_heap_mb = 32;
  double scale = 1.0;         ///< clock: scaled only
  enum class Overrun : std::uint8_t { kSkip, kAbort } overrun = Overrun::kSkip;
  std::int64_t abort_after = 10; ///< overrun abort: consecutive misses that end the run
};

struct Scenario {
  std::string file;
  std::string name;
  std::string description;
  double duration = 0;   ///< s
  std::uint64_t seed = 0;
  double rate_hz = 1000;
  ClockKind clock = ClockKind::kSim;
  bool require_realtime = false;
  /// A supervisor task is expected to see non-finite outputs of other tasks
  /// (a failsafe scenario): without it, one contained fault fails the run's
  /// automatic expectation `no_contained_faults`.
  bool expect_faults = false;
  RealtimeConfig realtime;
  std::string vehicle_file;  ///< resolved path or ""
  ConfigNode vehicle;        ///< the vehicle file (null when none); its messages say what chose it
  /// `model:` what the control stack believes: the tasks' vehicle-keyed
  /// defaults come from model_vehicle (another file, or the plant's vehicle
  /// file) with the relative errors of `mismatch` applied; the plant's from
  /// `vehicle`. Without `model:`, both are `vehicle`.
  struct Mismatch {
    std::string key;        ///< dotted vehicle key, e.g. "rotor.k_f"
    double error = 0;       ///< the relative error applied: value * (1 + error)
    double sigma = 0;       ///< > 0: error drawn from N(0, sigma^2) with the run's seed
    double before = 0;      ///< the first value before (an array: its first element)
    Source src;
  };
  bool has_model = false;
  std::string model_file;    ///< resolved path of the model's vehicle file
  ConfigNode model_vehicle;  ///< the model, mismatch applied
  std::vector<Mismatch> mismatch;
  /// The vehicle file a task's parameters default from (model or vehicle).
  const ConfigNode& task_vehicle() const { return has_model ? model_vehicle : vehicle; }
  const std::string& task_vehicle_file() const { return has_model ? model_file : vehicle_file; }
  State initial_state{};
  PluginConfig plant;
  std::vector<PluginConfig> tasks;  ///< sorted by name
  Source tasks_src;                 ///< the `tasks` section
  std::vector<SignalDecl> signals;
  std::vector<TimelineEvent> timeline;  ///< sorted by time, stable
  std::vector<PluginConfig> swaps;      ///< the replacement plugins of `swap` events
  std::vector<ExpectationConfig> expectations;
  std::vector<ExpectationConfig> metrics;
  RecordConfig record;
  DdsConfig dds;
  std::vector<DerivedConfig> derived;
  std::vector<StopCondition> stop_if;
  std::vector<TableConfig> tables;
  std::vector<PlotConfig> plots;
  /// Things that are allowed but probably not meant (events after the end,
  /// windows cut by the end); the CLI prints them.
  std::vector<std::string> warnings;
};

/// Parse `path` with `overrides` ("key.path=value", value parsed as YAML)
/// applied. Throws ScenarioError "file:line:col: key: message".
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// A name that can be a file or folder name on its own (a scenario's or a
/// sweep's name becomes out/<name>): 1 to 64 of [A-Za-z0-9_.-], not starting
/// with '.' or '-' (so no "..", no hidden file, no option).
bool file_name_ok(const std::string& name);

/// How many base periods one period of `rate_hz` is: base_hz / rate_hz when
/// that is a whole number from 1 to 2^53 (to 1e-9 relative), otherwise 0 (the
/// rate does not divide the base rate: faster than it, not a divisor, below
/// base / 2^53 or not finite). The one test of a task's, the log's and a DDS
/// topic's rate.
std::int64_t rate_divisor(double base_hz, double rate_hz);

/// Unit quaternion (w, x, y, z) from ZYX roll, pitch, yaw.
void quaternion_from_rpy(double roll, double pitch, double yaw, double q[4]);

}  // namespace omniexec
