// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <sstream>

namespace omniexec {
namespace fs = std::filesystem;

void quaternion_from_rpy(double roll, double pitch, double yaw, double q[4]) {
  const double cr = std::cos(roll / 2), sr = std::sin(roll / 2);
  const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
  const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
  q[0] = cr * cp * cy + sr * sp * sy;
  q[1] = sr * cp * cy - cr * sp * sy;
  q[2] = cr * sp * cy + sr * cp * sy;
  q[3] = cr * cp * sy - sr * sp * cy;
}

namespace {

constexpr double kMaxTicks = 9007199254740992.0;  // 2^53

}  // namespace

bool file_name_ok(const std::string& n) {
  if (n.empty() || n.size() > 64 || n[0] == '.' || n[0] == '-') return false;
  return std::all_of(n.begin(), n.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
  });
}

namespace {

// A name of a task, a signal or a port: [A-Za-z_][A-Za-z0-9_]*, at most 64
// characters. Names reach log headers, expressions, plot labels and DDS.
bool identifier_ok(const std::string& n) {
  if (n.empty() || n.size() > 64 || (n[0] >= '0' && n[0] <= '9')) return false;
  return std::all_of(n.begin(), n.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// Free text that reaches plots and reports (titles, labels): no control
// characters (a newline would start a new gnuplot command). Returns the
// index of the first one, or npos.
std::size_t control_char_at(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) return i;
  }
  return std::string::npos;
}

std::string printable(const std::string& n);

// A string that reaches plots, tables or the console: no control characters.
std::string read_text(const Locator& loc, const YAML::Node& n, const std::string& key) {
  std::string text = read_string(loc, n, key);
  if (const std::size_t at = control_char_at(text); at != std::string::npos) {
    loc.fail(n, key,
             "'" + printable(text) + "' holds a control character at offset " + std::to_string(at) +
                 " (text that reaches plots and reports is one line of printable characters)");
  }
  return text;
}

// A task or signal name (identifier_ok), or fail naming the rule.
std::string read_name(const Locator& loc, const YAML::Node& n, const std::string& key,
                      const std::string& text, const char* what) {
  if (!identifier_ok(text)) {
    loc.fail(n, key,
             std::string("'") + printable(text) + "' is not a valid " + what +
                 " name: 1 to 64 of A-Z a-z 0-9 _, not starting with a digit");
  }
  return text;
}

// A name for messages: control characters shown as \xNN, cut to 80 characters.
std::string printable(const std::string& n) {
  std::string out;
  for (unsigned char c : n.substr(0, 80)) {
    if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return n.size() > 80 ? out + "..." : out;
}

// Apply "a.b.c=value": walk maps, creating missing keys.
void apply_override(YAML::Node& root, const std::string& text, Locator& loc) {
  auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError("--set " + text + ": expected key=value, e.g. plant.params.mass=2");
  }
  const std::string key = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw ScenarioError("--set " + text + ": value is not valid YAML: " + e.msg);
  }
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const auto& p : parts) {
    if (p.empty()) throw ScenarioError("--set " + text + ": empty key component in '" + key + "'");
  }
    // Walk (and create) the parent maps. Node::reset rebinds a handle;
  // assignment would overwrite the node it refers to.
  YAML::Node cur;
  cur.reset(root);
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = cur[parts[i]];
    // Shorthands "plant: name" and "tasks: {x: name}" become {plugin: name}
    // so plant.params.k=v and tasks.x.rate=v work.
    const bool plugin_node = (i == 0 && parts[0] == "plant") || (i == 1 && parts[0] == "tasks");
    if (plugin_node && next.IsDefined() && next.IsScalar()) {
      YAML::Node m(YAML::NodeType::Map);
      m["plugin"] = next.Scalar();
      cur[parts[i]] = m;
      next.reset(cur[parts[i]]);
    }
    if (!next.IsDefined() || next.IsNull()) {
      cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next.reset(cur[parts[i]]);
    } else if (!next.IsMap()) {
      throw ScenarioError("--set " + text + ": '" + parts[i] + "' is not a map");
    }
    cur.reset(next);
  }
  YAML::Node& parent = cur;
  parent[parts.back()] = parsed;
  loc.add_override(key, text);
}

bool present(const YAML::Node& n) { return n.IsDefined() && !n.IsNull(); }

double positive(const Locator& loc, const YAML::Node& n, const std::string& key) {
  double v = read_double(loc, n, key);
  if (!(v > 0)) loc.fail(n, key, "must be > 0, got " + format_double(v));
  return v;
}

std::map<std::string, std::string> read_remap(const Locator& loc, const YAML::Node& n,
                                              const std::string& key) {
  std::map<std::string, std::string> out;
  if (!present(n)) return out;
  if (!n.IsMap()) loc.fail(n, key, "expected a map port: signal");
  for (const auto& kv : n) {
    const std::string port = read_key(loc, kv.first, key);
    const std::string k = join_key(key, port);
    out[port] = read_name(loc, kv.second, k, read_string(loc, kv.second, k), "signal");
  }
  return out;
}

PluginConfig read_plugin(const Locator& loc, const YAML::Node& n, const std::string& key,
                         const std::string& instance, bool is_plant) {
  PluginConfig pc;
  pc.instance = instance;
  pc.node = n;
  pc.key = key;
  pc.params_key = key + ".params";
  if (n.IsScalar()) {
    pc.plugin = n.Scalar();
    return pc;
  }
  if (is_plant) {
    check_keys(loc, n, key, {"plugin", "params", "remap", "delayed"});
  } else {
    check_keys(loc, n, key, {"plugin", "params", "remap", "rate", "delayed"});
  }
  const YAML::Node p = n["plugin"];
  if (!present(p)) loc.fail(n, key, "missing 'plugin' (the plugin name, e.g. plugin: pid)");
  pc.plugin = read_string(loc, p, key + ".plugin");
  if (present(n["params"])) pc.params = n["params"];
  pc.remap = read_remap(loc, n["remap"], key + ".remap");
  if (present(n["delayed"])) {
    const YAML::Node& d = n["delayed"];
    if (!d.IsSequence()) loc.fail(d, key + ".delayed", "expected a list of input port names");
    for (std::size_t i = 0; i < d.size(); ++i) {
      pc.delayed.push_back(read_string(loc, d[i], key + ".delayed[" + std::to_string(i) + "]"));
    }
  }
  if (!is_plant && present(n["rate"])) pc.rate_hz = positive(loc, n["rate"], key + ".rate");
  return pc;
}

}  // namespace

namespace {
FieldAssignment read_assignment(const Locator& loc, const std::string& signal, SignalType type,
                                const std::string& field_key, const YAML::Node& value,
                                const std::string& key) {
  const SignalTypeInfo& info = signal_type_info(type);
  FieldAssignment a;
  a.signal = signal;
  a.where = loc.at(value, key);
  std::string field = field_key;
  std::string component;
  int index = -1;
  if (auto br = field.find('['); br != std::string::npos) {
    auto close = field.find(']', br);
    if (close == std::string::npos || close + 1 != field.size()) {
      loc.fail(value, key, "bad index in '" + field_key + "'");
    }
    try {
      index = std::stoi(field.substr(br + 1, close - br - 1));
    } catch (...) {
      loc.fail(value, key, "bad index in '" + field_key + "'");
    }
    field = field.substr(0, br);
  } else if (auto dot = field.find('.'); dot != std::string::npos) {
    component = field.substr(dot + 1);
    field = field.substr(0, dot);
  }
  const FieldInfo* f = find_field(info, field);
  if (f == nullptr) {
    std::string list;
    for (const auto& fi : info.fields) list += (list.empty() ? "" : ", ") + std::string(fi.name);
    loc.fail(value, key,
             "signal '" + signal + "' (type " + info.name + ") has no field '" + field +
                 "' (fields: " + list + ")");
  }
  a.field = f->name;
  if (!component.empty()) {
    char buf[8];
    for (int i = 0; i < f->count; ++i) {
      if (component_name(*f, i, buf) == component) index = i;
    }
    if (index < 0) {
      loc.fail(value, key,
               "field '" + field + "' has no component '" + component + "' (components: " +
                   (std::string(f->components).empty() ? "0.." + std::to_string(f->count - 1)
                                                       : std::string(f->components)) +
                   ")");
    }
  }
  if (index >= f->count) {
    loc.fail(value, key,
             "index " + std::to_string(index) + " is out of range for field '" + field + "' of " +
                 std::to_string(f->count) + " elements");
  }
  if (index >= 0) {
    a.first = index;
    a.values = {read_double(loc, value, key)};
    return a;
  }
  if (f->kind == FieldKind::Quaternion && value.IsMap()) {
    check_keys(loc, value, key, {"rpy"});
    auto rpy = read_doubles(loc, value["rpy"], key + ".rpy");
    if (rpy.size() != 3) loc.fail(value["rpy"], key + ".rpy", "expected [roll, pitch, yaw] in rad");
    a.values.resize(4);
    quaternion_from_rpy(rpy[0], rpy[1], rpy[2], a.values.data());
    return a;
  }
  if (f->count == 1) {
    a.values = {read_double(loc, value, key)};
  } else if (f->kind == FieldKind::Quaternion) {
    // A quaternion as 4 numbers: must be unit (to 1e-6); normalised exactly.
    a.values = read_doubles(loc, value, key);
    if (a.values.size() != 4) {
      loc.fail(value, key,
               "field '" + field + "' has 4 elements, got " + std::to_string(a.values.size()) +
                   " (a quaternion also takes {rpy: [roll, pitch, yaw]})");
    }
    double n2 = 0;
    for (double v : a.values) n2 += v * v;
    const double n = std::sqrt(n2);
    if (!(std::abs(n - 1.0) <= 1e-6)) {
      loc.fail(value, key,
               "quaternion (w, x, y, z) must be unit, its norm is " + format_double(n) +
                   " (or give {rpy: [roll, pitch, yaw]})");
    }
    for (double& v : a.values) v /= n;
  } else {
    a.values = read_doubles(loc, value, key);
    if (static_cast<int>(a.values.size()) != f->count) {
      loc.fail(value, key,
               "field '" + field + "' has " + std::to_string(f->count) + " elements, got " +
                   std::to_string(a.values.size()));
    }
  }
  return a;
}

}  // namespace

FieldAssignment parse_assignment(const Locator& loc, const std::string& signal, SignalType type,
                                 const std::string& field_key, const YAML::Node& value,
                                 const std::string& key) {
  FieldAssignment a = read_assignment(loc, signal, type, field_key, value, key);
  // A signal value is data the tasks and the plant read: it must be finite
  // (the executive stops a run on a non-finite value, docs/timing.md).
  for (double v : a.values) {
    if (!std::isfinite(v)) {
      loc.fail(value, key, "signal values must be finite, got " + format_double(v));
    }
  }
  return a;
}

namespace {

std::vector<FieldAssignment> read_field_map(const Locator& loc, const YAML::Node& map,
                                            const std::string& key, const std::string& signal,
                                            SignalType type) {
  std::vector<FieldAssignment> out;
  if (!present(map)) return out;
  if (!map.IsMap()) loc.fail(map, key, "expected a map field: value");
  for (const auto& kv : map) {
    const std::string f = read_key(loc, kv.first, key);
    out.push_back(parse_assignment(loc, signal, type, f, kv.second, join_key(key, f)));
  }
  return out;
}

ExpectationConfig read_expectation(const Locator& loc, const YAML::Node& n, const std::string& key,
                                   bool bounded, double duration, std::vector<std::string>& warnings) {
  ExpectationConfig e;
  e.key = key;
  e.where = loc.at(n, key);
  if (bounded) {
    check_keys(loc, n, key, {"name", "metric", "timing", "stat", "window", "band", "below", "above"});
  } else {
    check_keys(loc, n, key, {"name", "metric", "timing", "stat", "window", "band"});
  }
  if (present(n["metric"]) == present(n["timing"])) {
    loc.fail(n, key,
             "give exactly one of 'metric' (an expression, e.g. norm(state.p_WB)) or 'timing' "
             "(wakeup, tick, plant, a task name, deadline_misses or skipped_releases)");
  }
  if (present(n["metric"])) {
    e.metric = read_string(loc, n["metric"], key + ".metric");
  } else {
    e.timing = read_string(loc, n["timing"], key + ".timing");
    e.stat = "p99";
  }
  e.name = present(n["name"]) ? read_text(loc, n["name"], key + ".name")
                              : (e.metric.empty() ? "timing " + e.timing : e.metric);
  if (present(n["stat"])) {
    e.stat = read_string(loc, n["stat"], key + ".stat");
    static const std::vector<std::string> kStats = {"final", "max",     "min",
                                                    "mean",  "rms",     "max_abs",
                                                    "settling_time"};
    static const std::vector<std::string> kTimingStats = {"p50", "p99", "p99.9", "max", "mean", "count"};
    const auto& stats = e.timing.empty() ? kStats : kTimingStats;
    if (std::find(stats.begin(), stats.end(), e.stat) == stats.end()) {
      loc.fail(n["stat"], key + ".stat",
               "unknown stat '" + e.stat + "' (use " +
                   (e.timing.empty() ? std::string("final, max, min, mean, rms, max_abs or settling_time")
                                     : std::string("p50, p99, p99.9, max, mean or count")) + ")");
    }
  }
  // settling_time: the time from the window's start after which |value| stays <= band.
  if (e.stat == "settling_time") {
    if (!present(n["band"])) {
      loc.fail(n["stat"], key + ".stat",
               "stat settling_time needs 'band: x' (|value| <= x counts as settled, in the metric's units)");
    }
    e.band = read_double(loc, n["band"], key + ".band");
    if (!std::isfinite(e.band) || e.band < 0) {
      loc.fail(n["band"], key + ".band", "band " + format_double(e.band) + " must be finite and >= 0");
    }
  } else if (present(n["band"])) {
    loc.fail(n["band"], key + ".band", "'band' is only for stat settling_time (this one is '" + e.stat + "')");
  }
  e.t0 = 0;
  e.t1 = duration;
  if (!e.timing.empty() && present(n["window"])) {
    loc.fail(n["window"], key + ".window", "a timing expectation covers the whole run: it takes no window");
  }
  if (!e.timing.empty() && (e.timing == "deadline_misses" || e.timing == "skipped_releases")) {
    if (present(n["stat"])) loc.fail(n["stat"], key + ".stat", "'" + e.timing + "' is a count: it takes no stat");
    e.stat = "count";
  }
  if (present(n["window"])) {
    auto w = read_doubles(loc, n["window"], key + ".window");
    if (w.size() != 2 || !(w[0] <= w[1]) || w[0] < 0) {
      loc.fail(n["window"], key + ".window",
               "expected [t_start, t_end] in s with 0 <= t_start <= t_end");
    }
    e.t0 = w[0];
    e.t1 = w[1];
    if (w[1] > duration + 1e-9) {
      e.t1 = duration;
      warnings.push_back(loc.at(n["window"], key + ".window") + ": window [" + format_double(w[0]) +
                         ", " + format_double(w[1]) + "] s ends after the run (" +
                         format_double(duration) + " s)" +
                         (w[0] > duration ? ": it holds no sample and the expectation fails"
                                          : ": cut to the end"));
      if (w[0] > duration) e.t0 = w[0];
    }
  }
  if (bounded) {
    const bool below = present(n["below"]);
    const bool above = present(n["above"]);
    if (below == above) loc.fail(n, key, "give exactly one bound: 'below: x' or 'above: x'");
    e.bound = below ? ExpectationConfig::Bound::kBelow : ExpectationConfig::Bound::kAbove;
    e.limit = read_double(loc, below ? n["below"] : n["above"], key + (below ? ".below" : ".above"));
  }
  return e;
}

}  // namespace

namespace {

// A ROS 2 name (topic prefix): "/" then tokens of [A-Za-z0-9_] separated by
// single "/", no token starting with a digit, no trailing "/" (ROS 2's rules
// for fully qualified names).
bool ros2_name_ok(const std::string& n) {
  if (n.size() < 2 || n[0] != '/' || n.back() == '/') return false;
  bool token_start = true;
  for (std::size_t i = 1; i < n.size(); ++i) {
    const char c = n[i];
    if (c == '/') {
      if (token_start) return false;  // "//"
      token_start = true;
      continue;
    }
    const bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    const bool digit = c >= '0' && c <= '9';
    if (!alpha && !digit) return false;
    if (token_start && digit) return false;
    token_start = false;
  }
  return true;
}

// dds.ros2: true | false | {enabled, clock, prefix, frames: {world, body, joystick}}
void read_ros2(const Locator& loc, const YAML::Node& n, Ros2Config& r) {
  if (!n.IsMap()) {
    r.enabled = read_bool(loc, n, "dds.ros2");
    return;
  }
  check_keys(loc, n, "dds.ros2", {"enabled", "clock", "prefix", "frames"});
  r.enabled = present(n["enabled"]) ? read_bool(loc, n["enabled"], "dds.ros2.enabled") : true;
  if (present(n["clock"])) r.clock = read_bool(loc, n["clock"], "dds.ros2.clock");
  if (present(n["prefix"])) {
    r.prefix = read_string(loc, n["prefix"], "dds.ros2.prefix");
    if (!ros2_name_ok(r.prefix)) {
      loc.fail(n["prefix"], "dds.ros2.prefix",
               "'" + r.prefix + "' is not a ROS 2 name: '/' then tokens of letters, digits and '_' "
               "separated by '/', none starting with a digit, no trailing '/' (e.g. /uav1/omniexec)");
    }
  }
  const YAML::Node& f = n["frames"];
  if (present(f)) {
    if (!f.IsMap()) loc.fail(f, "dds.ros2.frames", "expected a map {world, body, joystick}");
    check_keys(loc, f, "dds.ros2.frames", {"world", "body", "joystick"});
    for (auto [key, dest] : {std::pair{"world", &r.world_frame}, std::pair{"body", &r.body_frame},
                             std::pair{"joystick", &r.joystick_frame}}) {
      if (!present(f[key])) continue;
      const std::string what = std::string("dds.ros2.frames.") + key;
      *dest = read_string(loc, f[key], what);
      const bool space = dest->find_first_of(" \t\n\r") != std::string::npos;
      if (dest->empty() || (*dest)[0] == '/' || space) {
        loc.fail(f[key], what, "'" + *dest + "' is not a frame id: non-empty, no spaces, no leading '/' (tf2's rule)");
      }
    }
  }
  if (r.clock && !r.enabled) loc.fail(n["clock"], "dds.ros2.clock", "needs the mirrors on (dds.ros2.enabled: true)");
}

}  // namespace

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  Scenario s;
  s.file = path;
  s.locator = Locator(path);
  Locator& loc = s.locator;
  s.root = load_yaml_file(path, "scenario");
  if (!s.root.IsMap()) throw ScenarioError(path + ": a scenario is a YAML map (name, duration, plant, tasks, ...)");
  for (const auto& o : overrides) apply_override(s.root, o, loc);
  const YAML::Node& r = s.root;
  check_keys(loc, r, "",
             {"name", "description", "duration", "seed", "rate", "clock", "require_realtime",
              "realtime", "vehicle", "derived", "tables", "plots",
              "initial_state", "plant", "signals", "tasks", "timeline", "record", "expect",
              "metrics", "dds"});

  if (!present(r["name"])) loc.fail(r, "name", "missing (the scenario's name)");
  s.name = read_string(loc, r["name"], "name");
  // The name becomes the output folder out/<name> and file names: one path
  // component of safe characters, so it can never point elsewhere.
  if (!file_name_ok(s.name)) {
    loc.fail(r["name"], "name",
             "'" + printable(s.name) + "' is not a valid scenario name: 1 to 64 of the characters "
             "A-Z a-z 0-9 _ - . (not starting with '.' or '-'), as it names the output folder");
  }
  if (present(r["description"])) s.description = read_string(loc, r["description"], "description");
  if (!present(r["duration"])) loc.fail(r, "duration", "missing (run length in s)");
  s.duration = positive(loc, r["duration"], "duration");
  if (present(r["seed"])) {
    std::int64_t seed = read_int(loc, r["seed"], "seed");
    if (seed < 0) loc.fail(r["seed"], "seed", "must be >= 0");
    s.seed = static_cast<std::uint64_t>(seed);
  }
  if (present(r["rate"])) s.rate_hz = positive(loc, r["rate"], "rate");
  if (std::abs(s.rate_hz - std::round(s.rate_hz)) > 1e-9) {
    loc.fail(r["rate"], "rate", "base rate must be a whole number of Hz, got " + format_double(s.rate_hz));
  }
  if (present(r["clock"])) {
    s.clock = read_string(loc, r["clock"], "clock");
    if (s.clock != "sim" && s.clock != "realtime" && s.clock != "scaled") {
      loc.fail(r["clock"], "clock", "unknown clock '" + s.clock + "' (use sim, realtime or scaled)");
    }
  }
  if (present(r["require_realtime"])) {
    s.require_realtime = read_bool(loc, r["require_realtime"], "require_realtime");
  }
  if (present(r["realtime"])) {
    const YAML::Node& rt = r["realtime"];
    check_keys(loc, rt, "realtime",
               {"priority", "cpu", "lock_memory", "prefault_heap_mb", "scale", "overrun", "abort_after"});
    RealtimeConfig& c = s.realtime;
    if (present(rt["priority"])) {
      c.priority = static_cast<int>(read_int(loc, rt["priority"], "realtime.priority"));
      if (c.priority < 1 || c.priority > 99) {
        loc.fail(rt["priority"], "realtime.priority", "SCHED_FIFO priority must be in [1, 99], got " + std::to_string(c.priority));
      }
    }
    if (present(rt["cpu"])) {
      c.cpu = static_cast<int>(read_int(loc, rt["cpu"], "realtime.cpu"));
      if (c.cpu < -1) loc.fail(rt["cpu"], "realtime.cpu", "a CPU index >= 0, or -1 for no pinning");
    }
    if (present(rt["lock_memory"])) c.lock_memory = read_bool(loc, rt["lock_memory"], "realtime.lock_memory");
    if (present(rt["prefault_heap_mb"])) {
      c.prefault_heap_mb = read_double(loc, rt["prefault_heap_mb"], "realtime.prefault_heap_mb");
      if (c.prefault_heap_mb < 0 || c.prefault_heap_mb > 4096) {
        loc.fail(rt["prefault_heap_mb"], "realtime.prefault_heap_mb", "must be in [0, 4096] MiB");
      }
    }
    if (present(rt["scale"])) c.scale = positive(loc, rt["scale"], "realtime.scale");
    if (present(rt["overrun"])) {
      c.overrun = read_string(loc, rt["overrun"], "realtime.overrun");
      if (c.overrun != "skip" && c.overrun != "abort") {
        loc.fail(rt["overrun"], "realtime.overrun",
                 "unknown overrun policy '" + c.overrun + "' (use skip or abort)");
      }
    }
    if (present(rt["abort_after"])) {
      c.abort_after = read_int(loc, rt["abort_after"], "realtime.abort_after");
      if (c.abort_after < 1) loc.fail(rt["abort_after"], "realtime.abort_after", "must be >= 1");
    }
  }
  const double ticks = s.duration * s.rate_hz;
  // Tick indices are int64 and times t_k = k / rate are computed in double:
  // a run has at least one period and at most 2^53 (exact in a double).
  if (!(ticks >= 1 - 1e-9) || !(ticks <= kMaxTicks)) {
    loc.fail(r["duration"], "duration",
             format_double(s.duration) + " s at " + format_double(s.rate_hz) + " Hz is " +
                 format_double(ticks) + " periods; a run has from 1 to 2^53 periods");
  }
  if (std::abs(ticks - std::round(ticks)) > 1e-6) {
    loc.fail(r["duration"], "duration",
             format_double(s.duration) + " s is not a whole number of base periods at " +
                 format_double(s.rate_hz) + " Hz");
  }

  if (present(r["vehicle"])) {
    std::string v = read_string(loc, r["vehicle"], "vehicle");
    fs::path vp(v);
    if (vp.is_relative()) vp = fs::path(path).parent_path() / vp;
    s.vehicle_file = vp.lexically_normal().string();
    std::error_code ec;
    if (!fs::exists(s.vehicle_file, ec)) {
      loc.fail(r["vehicle"], "vehicle", "vehicle file '" + s.vehicle_file + "' does not exist");
    }
    // Every message about the vehicle file also says what chose it.
    const std::string chosen_by = "vehicle file chosen by " + loc.at(r["vehicle"], "vehicle") + " vehicle";
    try {
      s.vehicle = load_yaml_file(s.vehicle_file, "vehicle file");
    } catch (const ScenarioError& e) {
      throw ScenarioError(std::string(e.what()) + " (" + chosen_by + ")");
    }
    s.vehicle_locator = Locator(s.vehicle_file, chosen_by);
    if (!s.vehicle.IsMap()) {
      throw ScenarioError(s.vehicle_file + ": a vehicle file is a YAML map (" + chosen_by + ")");
    }
  }

  s.initial_state.q_WB[0] = 1.0;
  if (present(r["initial_state"])) {
    for (const auto& a : read_field_map(loc, r["initial_state"], "initial_state", "initial_state",
                                        SignalType::State)) {
      const FieldInfo* f = find_field(signal_type_info(SignalType::State), a.field);
      double* base = reinterpret_cast<double*>(&s.initial_state) + f->offset + a.first;
      std::copy(a.values.begin(), a.values.end(), base);
    }
  }

  if (!present(r["plant"])) loc.fail(r, "plant", "missing (the plant plugin, e.g. plant: msd)");
  s.plant = read_plugin(loc, r["plant"], "plant", "plant", true);
  s.plant.rate_hz = s.rate_hz;

  if (present(r["signals"])) {
    if (!r["signals"].IsMap()) loc.fail(r["signals"], "signals", "expected a map name: {type: ...}");
    for (const auto& kv : r["signals"]) {
      SignalDecl d;
      d.name = read_name(loc, kv.first, "signals", read_key(loc, kv.first, "signals"), "signal");
      const std::string key = "signals." + d.name;
      d.where = loc.at(kv.second, key);
      check_keys(loc, kv.second, key, {"type", "init"});
      if (!present(kv.second["type"])) loc.fail(kv.second, key, "missing 'type'");
      const std::string tname = read_string(loc, kv.second["type"], key + ".type");
      const SignalTypeInfo* ti = find_signal_type(tname);
      if (ti == nullptr) {
        std::string list;
        for (const auto& t : all_signal_types()) list += (list.empty() ? "" : ", ") + std::string(t.name);
        loc.fail(kv.second["type"], key + ".type", "unknown signal type '" + tname + "' (types: " + list + ")");
      }
      d.type = ti->type;
      d.init = read_field_map(loc, kv.second["init"], key + ".init", d.name, d.type);
      s.signals.push_back(std::move(d));
    }
  }

  if (present(r["tasks"])) {
    if (!r["tasks"].IsMap()) loc.fail(r["tasks"], "tasks", "expected a map name: {plugin: ...}");
    for (const auto& kv : r["tasks"]) {
      const std::string name = read_name(loc, kv.first, "tasks", read_key(loc, kv.first, "tasks"), "task");
      if (name == "plant" || name == "t") {
        loc.fail(kv.first, "tasks." + name, "'" + name + "' is reserved (the plant, the time)");
      }
      PluginConfig pc = read_plugin(loc, kv.second, "tasks." + name, name, false);
      if (pc.rate_hz == 0) pc.rate_hz = s.rate_hz;
      s.tasks.push_back(std::move(pc));
    }
    // Sort by name through indices: PluginConfig holds YAML::Node handles,
    // and yaml-cpp's Node assignment (which std::sort's swaps use) overwrites
    // the node a handle refers to instead of rebinding it. Copy construction
    // shares safely; moving the vector moves no element.
    std::vector<std::size_t> order(s.tasks.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return s.tasks[a].instance < s.tasks[b].instance;
    });
    std::vector<PluginConfig> sorted;
    sorted.reserve(order.size());
    for (std::size_t i : order) sorted.push_back(s.tasks[i]);
    s.tasks = std::move(sorted);
  }

  auto signal_type_of = [&](const std::string& name) -> const SignalDecl* {
    for (const auto& d : s.signals) {
      if (d.name == name) return &d;
    }
    return nullptr;
  };

  if (present(r["timeline"])) {
    const YAML::Node& tl = r["timeline"];
    if (!tl.IsSequence()) loc.fail(tl, "timeline", "expected a list of events");
    for (std::size_t i = 0; i < tl.size(); ++i) {
      const YAML::Node& e = tl[i];
      const std::string key = "timeline[" + std::to_string(i) + "]";
      check_keys(loc, e, key, {"at", "for", "set", "param", "swap"});
      TimelineEvent ev;
      ev.key = key;
      ev.where = loc.at(e, key);
      if (!present(e["at"])) loc.fail(e, key, "missing 'at' (event time in s)");
      ev.at = read_double(loc, e["at"], key + ".at");
      if (ev.at < 0) {
        loc.fail(e["at"], key + ".at", "event time " + format_double(ev.at) + " s is negative");
      }
      if (ev.at > s.duration) {
        s.warnings.push_back(loc.at(e["at"], key + ".at") + ": " + key + " at " + format_double(ev.at) +
                             " s is after the end of the run (" + format_double(s.duration) +
                             " s): it will not fire");
      }
      if (present(e["for"])) ev.duration = positive(loc, e["for"], key + ".for");
      const bool has_set = present(e["set"]);
      const bool has_param = present(e["param"]);
      const bool has_swap = present(e["swap"]);
      if (int(has_set) + int(has_param) + int(has_swap) != 1) {
        loc.fail(e, key, "an event has exactly one of 'set', 'param' or 'swap'");
      }
      if (has_swap) {
        ev.kind = TimelineEvent::Kind::kSwap;
        if (ev.duration > 0) loc.fail(e["for"], key + ".for", "'for' applies to 'set' events only");
        const YAML::Node& w = e["swap"];
        check_keys(loc, w, key + ".swap", {"task", "plugin", "params"});
        for (const char* k : {"task", "plugin"}) {
          if (!present(w[k])) loc.fail(w, key + ".swap", std::string("missing '") + k + "'");
        }
        ev.target = read_string(loc, w["task"], key + ".swap.task");
        const PluginConfig* old = nullptr;
        for (const auto& t : s.tasks) {
          if (t.instance == ev.target) old = &t;
        }
        if (old == nullptr) loc.fail(w["task"], key + ".swap.task", "no task named '" + ev.target + "'");
        PluginConfig pc;
        pc.instance = old->instance;
        pc.rate_hz = old->rate_hz;
        pc.remap = old->remap;
        pc.delayed = old->delayed;
        pc.plugin = read_string(loc, w["plugin"], key + ".swap.plugin");
        if (present(w["params"])) pc.params = w["params"];
        pc.params_key = key + ".swap.params";
        pc.node = w;
        pc.key = key + ".swap";
        ev.swap = s.swaps.size();
        s.swaps.push_back(pc);
      } else if (has_set) {
        ev.kind = TimelineEvent::Kind::kSet;
        const YAML::Node& set = e["set"];
        if (!set.IsMap()) loc.fail(set, key + ".set", "expected a map signal.field: value");
        for (const auto& kv : set) {
          const std::string full = read_key(loc, kv.first, key + ".set");
          const std::string fkey = key + ".set." + full;
          auto dot = full.find('.');
          if (dot == std::string::npos) loc.fail(kv.first, fkey, "expected signal.field, e.g. reference.p_WB");
          const std::string sig = full.substr(0, dot);
          const SignalDecl* d = signal_type_of(sig);
          if (d == nullptr) {
            loc.fail(kv.first, fkey,
                     "'" + sig + "' is not a scenario signal: only signals declared under "
                     "'signals:' can be set by the timeline (others have a plugin producer)");
          }
          ev.sets.push_back(parse_assignment(loc, sig, d->type, full.substr(dot + 1), kv.second, fkey));
        }
      } else {
        ev.kind = TimelineEvent::Kind::kParam;
        if (ev.duration > 0) loc.fail(e["for"], key + ".for", "'for' applies to 'set' events only");
        const YAML::Node& p = e["param"];
        check_keys(loc, p, key + ".param", {"task", "name", "value"});
        for (const char* k : {"task", "name", "value"}) {
          if (!present(p[k])) loc.fail(p, key + ".param", std::string("missing '") + k + "'");
        }
        ev.target = read_string(loc, p["task"], key + ".param.task");
        ev.param = read_string(loc, p["name"], key + ".param.name");
        ev.value = read_double(loc, p["value"], key + ".param.value");
        bool found = ev.target == "plant";
        for (const auto& t : s.tasks) found = found || t.instance == ev.target;
        if (!found) loc.fail(p["task"], key + ".param.task", "no task named '" + ev.target + "'");
      }
      s.timeline.push_back(std::move(ev));
    }
    std::stable_sort(s.timeline.begin(), s.timeline.end(),
                     [](const TimelineEvent& a, const TimelineEvent& b) { return a.at < b.at; });
  }

  if (present(r["record"])) {
    const YAML::Node& rec = r["record"];
    check_keys(loc, rec, "record", {"rate", "signals", "enabled"});
    s.record.where = loc.at(rec, "record");
    if (present(rec["rate"])) s.record.rate_hz = positive(loc, rec["rate"], "record.rate");
    if (present(rec["enabled"])) s.record.enabled = read_bool(loc, rec["enabled"], "record.enabled");
    if (present(rec["signals"])) {
      if (!rec["signals"].IsSequence()) loc.fail(rec["signals"], "record.signals", "expected a list of signal names");
      for (std::size_t i = 0; i < rec["signals"].size(); ++i) {
        s.record.signals.push_back(read_string(loc, rec["signals"][i], "record.signals[" + std::to_string(i) + "]"));
      }
    }
  }
  // dds: {enabled, domain, topics: {name: {signal, rate}}, config}
  {
    DdsConfig& d = s.dds;
    const YAML::Node& dn = r["dds"];
    if (present(dn)) {
      if (!dn.IsMap()) loc.fail(dn, "dds", "expected a map {enabled, domain, topics, config}");
      check_keys(loc, dn, "dds",
                 {"enabled", "domain", "topics", "config", "wait_for_readers", "wait_timeout", "ros2", "vehicle_id"});
      if (present(dn["vehicle_id"])) {
        // The vehicle's topics: omniexec/<id>/... (omniexec/dds_pairing.hpp has the same rule).
        d.vehicle_id = read_string(loc, dn["vehicle_id"], "dds.vehicle_id");
        bool ok = d.vehicle_id.size() <= 32 && d.vehicle_id != "joystick";
        for (char c : d.vehicle_id) {
          ok = ok && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_');
        }
        if (!ok) {
          loc.fail(dn["vehicle_id"], "dds.vehicle_id",
                   "'" + d.vehicle_id + "' is not a vehicle id: 1 to 32 letters, digits or '_' (not 'joystick'), "
                   "or empty for the default topic names");
        }
      }
      if (present(dn["ros2"])) read_ros2(loc, dn["ros2"], d.ros2);
      if (present(dn["wait_for_readers"])) {
        d.wait_for_readers = read_int(loc, dn["wait_for_readers"], "dds.wait_for_readers");
        if (d.wait_for_readers < 0) loc.fail(dn["wait_for_readers"], "dds.wait_for_readers", "must be >= 0");
      }
      if (present(dn["wait_timeout"])) d.wait_timeout_s = positive(loc, dn["wait_timeout"], "dds.wait_timeout");
      d.where = loc.at(dn, "dds");
      d.enabled = true;
      if (present(dn["enabled"])) d.enabled = read_bool(loc, dn["enabled"], "dds.enabled");
      if (present(dn["domain"])) {
        d.domain = read_int(loc, dn["domain"], "dds.domain");
        if (d.domain < 0 || d.domain > 230) {
          loc.fail(dn["domain"], "dds.domain", "domain " + std::to_string(d.domain) + " is outside [0, 230]");
        }
      }
      if (present(dn["config"])) {
        fs::path cp(read_string(loc, dn["config"], "dds.config"));
        if (cp.is_relative()) cp = fs::path(path).parent_path() / cp;
        std::error_code aec;
        d.config = fs::absolute(cp, aec).lexically_normal().string();  // file:// needs an absolute path
        std::error_code ec;
        if (!fs::exists(d.config, ec)) {
          loc.fail(dn["config"], "dds.config", "DDS configuration file '" + d.config + "' does not exist");
        }
      }
      if (present(dn["topics"])) {
        const YAML::Node& tn = dn["topics"];
        if (!tn.IsMap()) loc.fail(tn, "dds.topics", "expected a map name: {signal: ..., rate: ...}");
        for (const auto& kv : tn) {
          DdsTopicConfig t;
          t.name = read_key(loc, kv.first, "dds.topics");
          t.key = "dds.topics." + t.name;
          t.where = loc.at(kv.second, t.key);
          if (t.name.empty() || t.name.find_first_of("/ .") != std::string::npos || t.name == "events") {
            loc.fail(kv.first, t.key, "invalid or reserved topic name '" + t.name + "'");
          }
          check_keys(loc, kv.second, t.key, {"signal", "rate"});
          t.signal = t.name;
          if (present(kv.second["signal"])) t.signal = read_string(loc, kv.second["signal"], t.key + ".signal");
          if (present(kv.second["rate"])) t.rate_hz = positive(loc, kv.second["rate"], t.key + ".rate");
          d.topics.push_back(t);
        }
      }
    }
    if (d.topics.empty()) {
      // Defaults: the vehicle stack's signals at 100 Hz; absent ones skipped.
      const char* defaults[][2] = {{"state", "state"},
                                   {"reference", "reference"},
                                   {"wrench_est", "wrench_est"},
                                   {"actuator_command", "actuator_cmd"},
                                   {"actuator_state", "actuator_state"},
                                   {"timing", "timing"}};
      for (const auto& def : defaults) {
        DdsTopicConfig t;
        t.name = def[0];
        t.signal = def[1];
        t.rate_hz = 100;
        t.required = false;
        t.key = "dds.topics." + t.name;
        t.where = d.where;
        d.topics.push_back(t);
      }
    }
    std::sort(d.topics.begin(), d.topics.end(),
              [](const DdsTopicConfig& a, const DdsTopicConfig& b) { return a.name < b.name; });
  }

  for (const char* section : {"expect", "metrics"}) {
    const YAML::Node& list = r[section];
    if (!present(list)) continue;
    if (!list.IsSequence()) loc.fail(list, section, "expected a list");
    const bool bounded = std::string(section) == "expect";
    for (std::size_t i = 0; i < list.size(); ++i) {
      auto e = read_expectation(loc, list[i], std::string(section) + "[" + std::to_string(i) + "]",
                                bounded, s.duration, s.warnings);
      (bounded ? s.expectations : s.metrics).push_back(std::move(e));
    }
  }
  auto valid_name = [](const std::string& n) {
    if (n.empty()) return false;
    for (char c : n) {
      if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
    }
    return true;
  };
  if (present(r["derived"])) {
    const YAML::Node& d = r["derived"];
    if (!d.IsMap()) loc.fail(d, "derived", "expected a map name: expression (or name: {expr: ..., unit: ...})");
    for (const auto& kv : d) {
      DerivedConfig dc;
      dc.name = read_key(loc, kv.first, "derived");
      dc.key = "derived." + dc.name;
      if (!valid_name(dc.name)) loc.fail(kv.first, dc.key, "a derived name is letters, digits and '_'");
      if (kv.second.IsMap()) {
        check_keys(loc, kv.second, dc.key, {"expr", "unit"});
        if (!present(kv.second["expr"])) loc.fail(kv.second, dc.key, "missing 'expr'");
        dc.expr = read_string(loc, kv.second["expr"], dc.key + ".expr");
        if (present(kv.second["unit"])) dc.unit = read_text(loc, kv.second["unit"], dc.key + ".unit");
      } else {
        dc.expr = read_string(loc, kv.second, dc.key);
      }
      s.derived.push_back(std::move(dc));
    }
  }
  std::vector<std::string> metric_names;
  for (const auto& e : s.expectations) metric_names.push_back(e.name);
  for (const auto& e : s.metrics) metric_names.push_back(e.name);
  if (present(r["tables"])) {
    const YAML::Node& list = r["tables"];
    if (!list.IsSequence()) loc.fail(list, "tables", "expected a list of tables");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node& t = list[i];
      TableConfig tc;
      tc.key = "tables[" + std::to_string(i) + "]";
      check_keys(loc, t, tc.key, {"name", "title", "rows", "columns", "cell", "format"});
      for (const char* k : {"name", "rows", "columns", "cell"}) {
        if (!present(t[k])) loc.fail(t, tc.key, std::string("missing '") + k + "'");
      }
      tc.name = read_string(loc, t["name"], tc.key + ".name");
      if (!valid_name(tc.name)) loc.fail(t["name"], tc.key + ".name", "a table name is letters, digits and '_' (it names the files)");
      if (present(t["title"])) tc.title = read_text(loc, t["title"], tc.key + ".title");
      if (present(t["format"])) {
        tc.format = read_string(loc, t["format"], tc.key + ".format");
        if (tc.format.size() < 2 || tc.format[0] != '%' || tc.format.find('%', 1) != std::string::npos ||
            std::string("eEfgG").find(tc.format.back()) == std::string::npos) {
          loc.fail(t["format"], tc.key + ".format", "a printf format for one double, e.g. %.3f or %.4g");
        }
      }
      tc.cell = read_string(loc, t["cell"], tc.key + ".cell");
      for (const char* k : {"rows", "columns"}) {
        if (!t[k].IsSequence()) loc.fail(t[k], tc.key + "." + k, "expected a list of names");
        for (std::size_t j = 0; j < t[k].size(); ++j) {
          (std::string(k) == "rows" ? tc.rows : tc.columns)
              .push_back(read_text(loc, t[k][j], tc.key + "." + k + "[" + std::to_string(j) + "]"));
        }
      }
      for (const auto& row : tc.rows) {
        for (const auto& col : tc.columns) {
          std::string name = tc.cell;
          for (auto [pat, val] : {std::pair<std::string, std::string>{"{row}", row}, {"{column}", col}}) {
            for (auto pos = name.find(pat); pos != std::string::npos; pos = name.find(pat)) name.replace(pos, pat.size(), val);
          }
          if (std::find(metric_names.begin(), metric_names.end(), name) == metric_names.end()) {
            loc.fail(t["cell"], tc.key + ".cell",
                     "cell (" + row + ", " + col + ") names '" + name + "', which is no metric or expectation");
          }
        }
      }
      s.tables.push_back(std::move(tc));
    }
  }
  if (present(r["plots"])) {
    const YAML::Node& list = r["plots"];
    if (!list.IsSequence()) loc.fail(list, "plots", "expected a list of plots");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node& p = list[i];
      PlotConfig pc;
      pc.key = "plots[" + std::to_string(i) + "]";
      check_keys(loc, p, pc.key, {"name", "title", "ylabel", "window", "series"});
      if (!present(p["name"])) loc.fail(p, pc.key, "missing 'name'");
      pc.name = read_string(loc, p["name"], pc.key + ".name");
      if (!valid_name(pc.name)) loc.fail(p["name"], pc.key + ".name", "a plot name is letters, digits and '_' (it names the file)");
      if (present(p["title"])) pc.title = read_text(loc, p["title"], pc.key + ".title");
      if (present(p["ylabel"])) pc.ylabel = read_text(loc, p["ylabel"], pc.key + ".ylabel");
      if (present(p["window"])) {
        auto w = read_doubles(loc, p["window"], pc.key + ".window");
        if (w.size() != 2 || !(w[0] < w[1]) || w[0] < 0) {
          loc.fail(p["window"], pc.key + ".window", "expected [t_start, t_end] in s with 0 <= t_start < t_end");
        }
        pc.t0 = w[0];
        pc.t1 = w[1];
      }
      if (!present(p["series"]) || !p["series"].IsSequence() || p["series"].size() == 0) {
        loc.fail(p, pc.key + ".series", "expected a list of series {column: ..., style: ..., label: ...}");
      }
      for (std::size_t j = 0; j < p["series"].size(); ++j) {
        const YAML::Node& sn = p["series"][j];
        const std::string skey = pc.key + ".series[" + std::to_string(j) + "]";
        check_keys(loc, sn, skey, {"column", "style", "label"});
        PlotConfig::Series se;
        if (!present(sn["column"])) loc.fail(sn, skey, "missing 'column'");
        se.column = read_string(loc, sn["column"], skey + ".column");
        if (present(sn["style"])) {
          se.style = read_string(loc, sn["style"], skey + ".style");
          if (se.style != "solid" && se.style != "dotted" && se.style != "dashed" && se.style != "points") {
            loc.fail(sn["style"], skey + ".style", "unknown style '" + se.style + "' (use solid, dotted, dashed or points)");
          }
        }
        se.label = present(sn["label"]) ? read_text(loc, sn["label"], skey + ".label") : se.column;
        pc.series.push_back(std::move(se));
      }
      s.plots.push_back(std::move(pc));
    }
  }
  return s;
}

}  // namespace omniexec
