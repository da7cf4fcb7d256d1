// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Scenario files: parsing, --set overrides and structural checks. The format
// is documented in docs/scenarios.md. Non-real-time.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "omniexec/signals.hpp"
#include "yaml_util.hpp"

namespace omniexec {

struct PluginConfig {
  std::string instance;  ///< "plant" or the task's name
  std::string plugin;
  double rate_hz = 0;    ///< tasks: own rate; plant: base rate
  YAML::Node params;
  std::string params_key;                     ///< e.g. "tasks.controller.params"
  std::map<std::string, std::string> remap;   ///< port -> signal
  /// Input ports that read the previous tick's value of their signal (a unit
  /// delay): they do not order the tasks, so they may close a loop.
  std::vector<std::string> delayed;
  YAML::Node node;                            ///< for locations
  std::string key;                            ///< e.g. "tasks.controller"
};

/// A value for part of a signal: field `field`, components [first, first+n).
struct FieldAssignment {
  std::string signal;
  std::string field;
  int first = 0;
  std::vector<double> values;
  std::string where;
};

struct SignalDecl {
  std::string name;
  SignalType type;
  std::vector<FieldAssignment> init;
  std::string where;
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
  std::string where;
  std::string key;      ///< e.g. "timeline[2]"
};

struct ExpectationConfig {
  std::string name;
  std::string metric;  ///< expression text ("" for a timing expectation)
  /// Timing expectation: "wakeup", "tick", "plant", a task name,
  /// "deadline_misses" or "skipped_releases"; evaluated at the end of the
  /// run from the timing accounting (stat p50|p99|p99.9|max|mean|count;
  /// durations in s).
  std::string timing;
  std::string stat = "final";  ///< final|max|min|mean|rms|max_abs|settling_time
  double band = 0;     ///< settling_time only: |value| <= band is settled (metric units)
  double t0 = 0;
  double t1 = 0;       ///< window, s; default the whole run
  enum class Bound { kNone, kBelow, kAbove } bound = Bound::kNone;
  double limit = 0;
  std::string where;
  std::string key;
};

struct RecordConfig {
  double rate_hz = 0;  ///< 0 = base rate
  std::vector<std::string> signals;  ///< empty = all
  bool enabled = true;
  std::string where;
};

/// A named expression evaluated every tick and recorded as the log column
/// "derived.<name> [unit]"; metrics and expectations may use derived.<name>.
struct DerivedConfig {
  std::string name;
  std::string expr;
  std::string unit = "-";
  std::string key;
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
  std::string key;
};

/// A plot of log columns against t written after the run as
/// OUT/plots/<name>.png (gnuplot).
struct PlotConfig {
  struct Series {
    std::string column;  ///< log column name without the unit, e.g. state.p_WB.x
    std::string style = "solid";  ///< solid | dotted | dashed | points
    std::string label;
  };
  std::string name;
  std::string title;
  std::string ylabel;
  double t0 = 0, t1 = 0;  ///< window [s]; t1 = 0: the whole run
  std::vector<Series> series;
  std::string key;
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

struct RealtimeConfig {
  int priority = 80;          ///< SCHED_FIFO priority, 1..99
  int cpu = -1;               ///< CPU to pin the tick thread to, -1 none
  bool lock_memory = true;
  double prefault_heap_mb = 32;
  double scale = 1.0;         ///< clock: scaled only
  std::string overrun = "skip";  ///< skip | abort
  std::int64_t abort_after = 10; ///< overrun abort: consecutive misses that end the run
};

struct Scenario {
  std::string file;
  std::string name;
  std::string description;
  double duration = 0;   ///< s
  std::uint64_t seed = 0;
  double rate_hz = 1000;
  std::string clock = "sim";  ///< sim | realtime | scaled
  bool require_realtime = false;
  RealtimeConfig realtime;
  std::string vehicle_file;  ///< resolved path or ""
  YAML::Node vehicle;        ///< vehicle file root
  Locator vehicle_locator;
  State initial_state{};
  PluginConfig plant;
  std::vector<PluginConfig> tasks;  ///< sorted by name
  std::vector<SignalDecl> signals;
  std::vector<TimelineEvent> timeline;  ///< sorted by time, stable
  /// The replacement plugins of `swap` timeline events (kept apart from the
  /// sorted timeline: PluginConfig holds YAML::Node handles, which must not
  /// be assigned over).
  std::vector<PluginConfig> swaps;
  std::vector<ExpectationConfig> expectations;
  std::vector<ExpectationConfig> metrics;
  RecordConfig record;
  DdsConfig dds;
  std::vector<DerivedConfig> derived;
  std::vector<TableConfig> tables;
  std::vector<PlotConfig> plots;
  Locator locator;
  YAML::Node root;
  /// Things that are allowed but probably not meant (events after the end,
  /// windows cut by the end); the CLI prints them.
  std::vector<std::string> warnings;
};

/// Parse `path` with `overrides` ("key.path=value", value parsed as YAML)
/// applied. Throws ScenarioError "file:line:col: key: message".
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// Parse a field assignment key "signal.field" or "signal.field.x" or
/// "signal.field[2]" against a signal of `type`; `value` is a number, a list,
/// or for a 4-element quaternion field {rpy: [roll, pitch, yaw]}.
FieldAssignment parse_assignment(const Locator& loc, const std::string& signal,
                                 SignalType type, const std::string& field_key,
                                 const YAML::Node& value, const std::string& key);

/// A name that can be a file or folder name on its own (a scenario's or a
/// sweep's name becomes out/<name>): 1 to 64 of [A-Za-z0-9_.-], not starting
/// with '.' or '-' (so no "..", no hidden file, no option).
bool file_name_ok(const std::string& name);

/// Unit quaternion (w, x, y, z) from ZYX roll, pitch, yaw.
void quaternion_from_rpy(double roll, double pitch, double yaw, double q[4]);

}  // namespace omniexec
