// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// load_scenario(): the scenario file, read into a configuration tree
// (yaml_reader.hpp), checked section by section into plain data.
#include "scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "omniexec/format.hpp"
#include "omniexec/plugin.hpp"
#include "yaml_reader.hpp"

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

const char* to_string(Stat stat) noexcept {
  switch (stat) {
    case Stat::kFinal: return "final";
    case Stat::kMax: return "max";
    case Stat::kMin: return "min";
    case Stat::kMean: return "mean";
    case Stat::kRms: return "rms";
    case Stat::kMaxAbs: return "max_abs";
    case Stat::kSettlingTime: return "settling_time";
    case Stat::kP50: return "p50";
    case Stat::kP99: return "p99";
    case Stat::kP999: return "p99.9";
    case Stat::kTimingMax: return "max";
    case Stat::kTimingMean: return "mean";
    case Stat::kCount: return "count";
  }
  return "?";
}

const char* to_string(ClockKind clock) noexcept {
  switch (clock) {
    case ClockKind::kSim: return "sim";
    case ClockKind::kRealtime: return "realtime";
    case ClockKind::kScaled: return "scaled";
  }
  return "?";
}

bool file_name_ok(const std::string& n) {
  if (n.empty() || n.size() > 64 || n[0] == '.' || n[0] == '-') return false;
  return std::all_of(n.begin(), n.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
  });
}

namespace {

constexpr double kMaxTicks = 9007199254740992.0;  // 2^53

}  // namespace

std::int64_t rate_divisor(double base_hz, double rate_hz) {
  const double d = base_hz / rate_hz;
  // !(a && b) also catches NaN; the bound keeps the conversion defined.
  if (!(d >= 1 - 1e-9 && d <= kMaxTicks)) return 0;
  const double r = std::round(d);
  if (r < 1 || std::abs(d - r) > 1e-9 * r) return 0;
  return static_cast<std::int64_t>(r);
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

// Free text that reaches plots, tables or the console (titles, labels,
// names): one line of printable characters. A line break in a plot label
// would start a new gnuplot command.
std::string read_text(const ConfigNode& n) {
  std::string text = read_string(n);
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      n.fail("'" + printable(text) + "' holds a control character at offset " + std::to_string(i) +
             " (text that reaches plots and reports is one line of printable characters)");
    }
  }
  return text;
}

// A task or signal name (identifier_ok) written as `text` at `where`.
std::string checked_name(const std::string& text, const Source& where, const char* what) {
  if (!identifier_ok(text)) {
    where.fail(std::string("'") + printable(text) + "' is not a valid " + what +
               " name: 1 to 64 of A-Z a-z 0-9 _, not starting with a digit");
  }
  return text;
}

Located<std::string> read_name(const ConfigNode& n, const char* what) {
  return {checked_name(read_string(n), n.src, what), n.src};
}

// A string that must be one of `allowed`.
std::string read_choice(const ConfigNode& n, std::initializer_list<const char*> allowed, const char* what) {
  const std::string v = read_string(n);
  std::string list;
  std::size_t i = 0;
  for (const char* a : allowed) {
    if (v == a) return v;
    list += std::string(i == 0 ? "" : i + 1 == allowed.size() ? " or " : ", ") + a;
    ++i;
  }
  n.fail("unknown " + std::string(what) + " '" + v + "' (use " + list + ")");
}

// ---- plugins -------------------------------------------------------------

PluginConfig read_plugin(const ConfigNode& n, const std::string& instance, bool is_plant) {
  PluginConfig pc;
  pc.instance = instance;
  pc.src = n.src;
  pc.plugin_src = n.src;
  pc.rate_src = n.src.child("rate");
  pc.params.src = n.src.child("params");
  if (n.is_scalar()) {
    pc.plugin = n.scalar;
    return pc;
  }
  if (is_plant) {
    check_keys(n, {"plugin", "params", "remap", "delayed"});
  } else {
    check_keys(n, {"plugin", "params", "remap", "rate", "delayed"});
  }
  const ConfigNode& p = n["plugin"];
  if (!p.present()) n.fail("missing 'plugin' (the plugin name, e.g. plugin: pid)");
  pc.plugin = read_string(p);
  pc.plugin_src = p.src;
  if (n["params"].present()) pc.params = n["params"];
  if (const ConfigNode& r = n["remap"]; r.present()) {
    if (!r.is_map()) r.fail("expected a map port: signal");
    for (const auto& e : r.entries) pc.remap[e.key] = read_name(e.value, "signal");
  }
  if (const ConfigNode& d = n["delayed"]; d.present()) {
    if (!d.is_list()) d.fail("expected a list of input port names");
    for (const auto& item : d.items) pc.delayed.push_back({read_string(item), item.src});
  }
  if (!is_plant && n["rate"].present()) {
    pc.rate_hz = read_positive(n["rate"]);
    pc.rate_src = n["rate"].src;
  }
  return pc;
}

// ---- signal values -----------------------------------------------------

// A field assignment "signal.field", "signal.field.x" or "signal.field[2]"
// (field_key is the part after the signal) to `value`: a number, a list, or
// for a quaternion field {rpy: [roll, pitch, yaw]}.
FieldAssignment read_assignment(const std::string& signal, SignalType type, const std::string& field_key,
                                const ConfigNode& value) {
  const SignalTypeInfo& info = signal_type_info(type);
  FieldAssignment a;
  a.signal = signal;
  a.src = value.src;
  std::string field = field_key;
  std::string component;
  int index = -1;
  if (auto br = field.find('['); br != std::string::npos) {
    auto close = field.find(']', br);
    if (close == std::string::npos || close + 1 != field.size()) value.fail("bad index in '" + field_key + "'");
    try {
      index = std::stoi(field.substr(br + 1, close - br - 1));
    } catch (...) {
      value.fail("bad index in '" + field_key + "'");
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
    value.fail("signal '" + signal + "' (type " + info.name + ") has no field '" + field + "' (fields: " + list + ")");
  }
  a.field = f->name;
  if (!component.empty()) {
    char buf[8];
    for (int i = 0; i < f->count; ++i) {
      if (component_name(*f, i, buf) == component) index = i;
    }
    if (index < 0) {
      value.fail("field '" + field + "' has no component '" + component + "' (components: " +
                 (std::string(f->components).empty() ? "0.." + std::to_string(f->count - 1)
                                                     : std::string(f->components)) +
                 ")");
    }
  }
  if (index >= f->count) {
    value.fail("index " + std::to_string(index) + " is out of range for field '" + field + "' of " +
               std::to_string(f->count) + " elements");
  }
  if (index >= 0) {
    a.first = index;
    a.values = {read_double(value)};
  } else if (f->kind == FieldKind::Quaternion && value.is_map()) {
    check_keys(value, {"rpy"});
    auto rpy = read_doubles(value["rpy"]);
    if (rpy.size() != 3) value["rpy"].fail("expected [roll, pitch, yaw] in rad");
    a.values.resize(4);
    quaternion_from_rpy(rpy[0], rpy[1], rpy[2], a.values.data());
  } else if (f->count == 1) {
    a.values = {read_double(value)};
  } else if (f->kind == FieldKind::Quaternion) {
    // A quaternion as 4 numbers: must be unit (to 1e-6); normalised exactly.
    a.values = read_doubles(value);
    if (a.values.size() != 4) {
      value.fail("field '" + field + "' has 4 elements, got " + std::to_string(a.values.size()) +
                 " (a quaternion also takes {rpy: [roll, pitch, yaw]})");
    }
    double n2 = 0;
    for (double v : a.values) n2 += v * v;
    const double n = std::sqrt(n2);
    if (!(std::abs(n - 1.0) <= 1e-6)) {
      value.fail("quaternion (w, x, y, z) must be unit, its norm is " + format_double(n) +
                 " (or give {rpy: [roll, pitch, yaw]})");
    }
    for (double& v : a.values) v /= n;
  } else {
    a.values = read_doubles(value);
    if (static_cast<int>(a.values.size()) != f->count) {
      value.fail("field '" + field + "' has " + std::to_string(f->count) + " elements, got " +
                 std::to_string(a.values.size()));
    }
  }
  // A signal value is data the tasks and the plant read: it must be finite
  // (the executive stops a run on a non-finite value, docs/timing.md).
  for (double v : a.values) {
    if (!std::isfinite(v)) value.fail("signal values must be finite, got " + format_double(v));
  }
  return a;
}

std::vector<FieldAssignment> read_field_map(const ConfigNode& map, const std::string& signal, SignalType type) {
  std::vector<FieldAssignment> out;
  if (!map.present()) return out;
  if (!map.is_map()) map.fail("expected a map field: value");
  for (const auto& e : map.entries) out.push_back(read_assignment(signal, type, e.key, e.value));
  return out;
}

// ---- sections ----------------------------------------------------------

void read_header(const ConfigNode& r, Scenario& s) {
  if (!r["name"].present()) r.fail_at("name", "missing (the scenario's name)");
  s.name = read_string(r["name"]);
  // The name becomes the output folder out/<name> and file names: one path
  // component of safe characters, so it can never point elsewhere.
  if (!file_name_ok(s.name)) {
    r["name"].fail("'" + printable(s.name) + "' is not a valid scenario name: 1 to 64 of the characters "
                   "A-Z a-z 0-9 _ - . (not starting with '.' or '-'), as it names the output folder");
  }
  if (r["description"].present()) s.description = read_string(r["description"]);
  if (!r["duration"].present()) r.fail_at("duration", "missing (run length in s)");
  s.duration = read_positive(r["duration"]);
  if (r["seed"].present()) {
    const std::int64_t seed = read_int(r["seed"]);
    if (seed < 0) r["seed"].fail("must be >= 0");
    s.seed = static_cast<std::uint64_t>(seed);
  }
  if (r["rate"].present()) s.rate_hz = read_positive(r["rate"]);
  if (std::abs(s.rate_hz - std::round(s.rate_hz)) > 1e-9) {
    r["rate"].fail("base rate must be a whole number of Hz, got " + format_double(s.rate_hz));
  }
  if (r["clock"].present()) {
    const std::string c = read_string(r["clock"]);
    if (c == "sim") s.clock = ClockKind::kSim;
    else if (c == "realtime") s.clock = ClockKind::kRealtime;
    else if (c == "scaled") s.clock = ClockKind::kScaled;
    else r["clock"].fail("unknown clock '" + c + "' (use sim, realtime or scaled)");
  }
  if (r["require_realtime"].present()) s.require_realtime = read_bool(r["require_realtime"]);
  if (r["expect_faults"].present()) s.expect_faults = read_bool(r["expect_faults"]);
  const double ticks = s.duration * s.rate_hz;
  // Tick indices are int64 and times t_k = k / rate are computed in double:
  // a run has at least one period and at most 2^53 (exact in a double).
  if (!(ticks >= 1 - 1e-9) || !(ticks <= kMaxTicks)) {
    r["duration"].fail(format_double(s.duration) + " s at " + format_double(s.rate_hz) + " Hz is " +
                       format_double(ticks) + " periods; a run has from 1 to 2^53 periods");
  }
  if (std::abs(ticks - std::round(ticks)) > 1e-6) {
    r["duration"].fail(format_double(s.duration) + " s is not a whole number of base periods at " +
                       format_double(s.rate_hz) + " Hz");
  }
}

void read_realtime(const ConfigNode& rt, RealtimeConfig& c) {
  if (!rt.present()) return;
  check_keys(rt, {"priority", "cpu", "lock_memory", "prefault_heap_mb", "scale", "overrun", "abort_after"});
  if (rt["priority"].present()) {
    c.priority = static_cast<int>(read_int(rt["priority"]));
    if (c.priority < 1 || c.priority > 99) {
      rt["priority"].fail("SCHED_FIFO priority must be in [1, 99], got " + std::to_string(c.priority));
    }
  }
  if (rt["cpu"].present()) {
    c.cpu = static_cast<int>(read_int(rt["cpu"]));
    if (c.cpu < -1) rt["cpu"].fail("a CPU index >= 0, or -1 for no pinning");
  }
  if (rt["lock_memory"].present()) c.lock_memory = read_bool(rt["lock_memory"]);
  if (rt["prefault_heap_mb"].present()) {
    c.prefault_heap_mb = read_double(rt["prefault_heap_mb"]);
    if (c.prefault_heap_mb < 0 || c.prefault_heap_mb > 4096) rt["prefault_heap_mb"].fail("must be in [0, 4096] MiB");
  }
  if (rt["scale"].present()) c.scale = read_positive(rt["scale"]);
  if (rt["overrun"].present()) {
    const std::string o = read_string(rt["overrun"]);
    if (o == "skip") c.overrun = RealtimeConfig::Overrun::kSkip;
    else if (o == "abort") c.overrun = RealtimeConfig::Overrun::kAbort;
    else rt["overrun"].fail("unknown overrun policy '" + o + "' (use skip or abort)");
  }
  if (rt["abort_after"].present()) {
    c.abort_after = read_int(rt["abort_after"]);
    if (c.abort_after < 1) rt["abort_after"].fail("must be >= 1");
  }
}

void read_vehicle(const ConfigNode& v, const std::string& path, Scenario& s) {
  if (!v.present()) return;
  fs::path vp(read_string(v));
  if (vp.is_relative()) vp = fs::path(path).parent_path() / vp;
  s.vehicle_file = vp.lexically_normal().string();
  std::error_code ec;
  if (!fs::exists(s.vehicle_file, ec)) v.fail("vehicle file '" + s.vehicle_file + "' does not exist");
  // Every message about the vehicle file also says what chose it.
  const std::string chosen_by = "vehicle file chosen by " + v.src.where + " vehicle";
  s.vehicle = load_config_file(s.vehicle_file, "vehicle file", chosen_by);
  if (!s.vehicle.is_map()) {
    throw ScenarioError(s.vehicle_file + ": a vehicle file is a YAML map (" + chosen_by + ")");
  }
}

// A draw from N(0, 1) for a named stream of the run's seed: Box-Muller on
// mt19937_64 (fully specified by the standard), so the same on every platform.
double standard_normal(std::uint64_t seed, const std::string& stream) {
  ConfigContext c;
  c.instance = "model";
  c.seed = seed;
  std::mt19937_64 g(c.stream_seed(stream));
  const double u1 = (static_cast<double>(g() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
  const double u2 = static_cast<double>(g() >> 11) * 0x1.0p-53;          // [0, 1)
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
}

// The node at a dotted key path of a vehicle tree, or nullptr.
ConfigNode* find_key(ConfigNode& root, const std::string& dotted) {
  ConfigNode* cur = &root;
  std::size_t start = 0;
  while (start <= dotted.size()) {
    std::size_t end = dotted.find('.', start);
    if (end == std::string::npos) end = dotted.size();
    ConfigNode* next = nullptr;
    for (auto& e : cur->entries) {
      if (e.key == std::string_view(dotted).substr(start, end - start)) next = &e.value;
    }
    if (next == nullptr) return nullptr;
    cur = next;
    start = end + 1;
  }
  return cur;
}

void read_model(const ConfigNode& m, const std::string& path, Scenario& s) {
  if (!m.present()) return;
  check_keys(m, {"vehicle", "mismatch"});
  s.has_model = true;
  if (m["vehicle"].present()) {
    fs::path vp(read_string(m["vehicle"]));
    if (vp.is_relative()) vp = fs::path(path).parent_path() / vp;
    s.model_file = vp.lexically_normal().string();
    std::error_code ec;
    if (!fs::exists(s.model_file, ec)) m["vehicle"].fail("vehicle file '" + s.model_file + "' does not exist");
    s.model_vehicle = load_config_file(s.model_file, "vehicle file",
                                       "the control model's vehicle file, chosen by " + m["vehicle"].src.where);
    if (!s.model_vehicle.is_map()) throw ScenarioError(s.model_file + ": a vehicle file is a YAML map");
  } else {
    if (!s.vehicle.present()) m.fail("model: without its own vehicle file the scenario needs a vehicle: file");
    s.model_file = s.vehicle_file;
    s.model_vehicle = s.vehicle;
  }
  const ConfigNode& mm = m["mismatch"];
  if (!mm.present()) return;
  if (!mm.is_map()) mm.fail("expected a map of vehicle keys to relative errors, e.g. {rotor.k_f: 0.05}");
  for (const auto& e : mm.entries) {
    Scenario::Mismatch x;
    x.key = e.key;
    x.src = e.value.src;
    if (e.value.is_map()) {
      check_keys(e.value, {"sigma"});
      x.sigma = read_double(e.value["sigma"]);
      if (!(std::isfinite(x.sigma) && x.sigma > 0 && x.sigma < 0.5)) {
        e.value["sigma"].fail("sigma must be in (0, 0.5) (a relative standard deviation)");
      }
      x.error = x.sigma * standard_normal(s.seed, "mismatch." + x.key);
    } else {
      x.error = read_double(e.value);
      if (!(std::isfinite(x.error) && x.error > -1.0 && x.error < 10.0)) {
        e.value.fail("a relative error must be in (-1, 10), e.g. 0.05 for +5 %");
      }
    }
    ConfigNode* target = find_key(s.model_vehicle, x.key);
    if (target == nullptr || !(target->is_scalar() || target->is_list())) {
      e.key_src.fail("no number or list of numbers '" + x.key + "' in the model's vehicle file " + s.model_file);
    }
    const std::string note = "with the mismatch " + format_double(100.0 * x.error) + " % of " + e.key_src.where +
                             " model.mismatch." + x.key;
    auto scale = [&](ConfigNode& n) {
      const double v = read_double(n);
      n.scalar = format_double(v * (1.0 + x.error));
      n.src.note = n.src.note.empty() ? note : n.src.note + "; " + note;
      return v;
    };
    if (target->is_scalar()) {
      x.before = scale(*target);
    } else {
      for (std::size_t i = 0; i < target->items.size(); ++i) {
        const double v = scale(target->items[i]);
        if (i == 0) x.before = v;
      }
    }
    s.mismatch.push_back(std::move(x));
  }
}

void read_tasks(const ConfigNode& t, Scenario& s) {
  s.tasks_src = t.src;
  if (!t.present()) return;
  if (!t.is_map()) t.fail("expected a map name: {plugin: ...}");
  for (const auto& e : t.entries) {
    const std::string name = checked_name(e.key, e.key_src, "task");
    if (name == "plant" || name == "t") e.key_src.fail("'" + name + "' is reserved (the plant, the time)");
    PluginConfig pc = read_plugin(e.value, name, false);
    if (pc.rate_hz == 0) pc.rate_hz = s.rate_hz;
    s.tasks.push_back(std::move(pc));
  }
  std::sort(s.tasks.begin(), s.tasks.end(),
            [](const PluginConfig& a, const PluginConfig& b) { return a.instance < b.instance; });
}

void read_signals(const ConfigNode& sig, Scenario& s) {
  if (!sig.present()) return;
  if (!sig.is_map()) sig.fail("expected a map name: {type: ...}");
  for (const auto& e : sig.entries) {
    SignalDecl d;
    d.name = checked_name(e.key, e.key_src, "signal");
    d.src = e.value.src;
    const ConfigNode& n = e.value;
    check_keys(n, {"type", "init"});
    if (!n["type"].present()) n.fail("missing 'type'");
    const std::string tname = read_string(n["type"]);
    const SignalTypeInfo* ti = find_signal_type(tname);
    if (ti == nullptr) {
      std::string list;
      for (const auto& t : all_signal_types()) list += (list.empty() ? "" : ", ") + std::string(t.name);
      n["type"].fail("unknown signal type '" + tname + "' (types: " + list + ")");
    }
    d.type = ti->type;
    d.init = read_field_map(n["init"], d.name, d.type);
    s.signals.push_back(std::move(d));
  }
}

void read_timeline(const ConfigNode& tl, Scenario& s) {
  if (!tl.present()) return;
  if (!tl.is_list()) tl.fail("expected a list of events");
  for (const ConfigNode& e : tl.items) {
    check_keys(e, {"at", "for", "set", "param", "swap"});
    TimelineEvent ev;
    ev.src = e.src;
    const std::string& key = e.src.key;
    if (!e["at"].present()) e.fail("missing 'at' (event time in s)");
    ev.at = read_double(e["at"]);
    if (ev.at < 0) e["at"].fail("event time " + format_double(ev.at) + " s is negative");
    if (ev.at > s.duration) {
      s.warnings.push_back(e["at"].src.where + ": " + key + " at " + format_double(ev.at) +
                           " s is after the end of the run (" + format_double(s.duration) + " s): it will not fire");
    }
    if (e["for"].present()) ev.duration = read_positive(e["for"]);
    const bool has_set = e["set"].present();
    const bool has_param = e["param"].present();
    const bool has_swap = e["swap"].present();
    if (int(has_set) + int(has_param) + int(has_swap) != 1) {
      e.fail("an event has exactly one of 'set', 'param' or 'swap'");
    }
    if (has_swap) {
      ev.kind = TimelineEvent::Kind::kSwap;
      if (ev.duration > 0) e["for"].fail("'for' applies to 'set' events only");
      const ConfigNode& w = e["swap"];
      check_keys(w, {"task", "plugin", "params"});
      for (const char* k : {"task", "plugin"}) {
        if (!w[k].present()) w.fail(std::string("missing '") + k + "'");
      }
      ev.target = read_string(w["task"]);
      const PluginConfig* old = nullptr;
      for (const auto& t : s.tasks) {
        if (t.instance == ev.target) old = &t;
      }
      if (old == nullptr) w["task"].fail("no task named '" + ev.target + "'");
      PluginConfig pc;
      pc.instance = old->instance;
      pc.rate_hz = old->rate_hz;
      pc.remap = old->remap;
      pc.delayed = old->delayed;
      pc.plugin = read_string(w["plugin"]);
      pc.plugin_src = w["plugin"].src;
      pc.params.src = w.src.child("params");
      if (w["params"].present()) pc.params = w["params"];
      pc.src = w.src;
      pc.rate_src = old->rate_src;
      ev.swap = s.swaps.size();
      s.swaps.push_back(std::move(pc));
    } else if (has_set) {
      ev.kind = TimelineEvent::Kind::kSet;
      const ConfigNode& set = e["set"];
      if (!set.is_map()) set.fail("expected a map signal.field: value");
      for (const auto& kv : set.entries) {
        auto dot = kv.key.find('.');
        if (dot == std::string::npos) kv.key_src.fail("expected signal.field, e.g. reference.p_WB");
        const std::string sig = kv.key.substr(0, dot);
        const SignalDecl* d = nullptr;
        for (const auto& decl : s.signals) {
          if (decl.name == sig) d = &decl;
        }
        if (d == nullptr) {
          kv.key_src.fail("'" + sig + "' is not a scenario signal: only signals declared under "
                          "'signals:' can be set by the timeline (others have a plugin producer)");
        }
        ev.sets.push_back(read_assignment(sig, d->type, kv.key.substr(dot + 1), kv.value));
      }
    } else {
      ev.kind = TimelineEvent::Kind::kParam;
      if (ev.duration > 0) e["for"].fail("'for' applies to 'set' events only");
      const ConfigNode& p = e["param"];
      check_keys(p, {"task", "name", "value"});
      for (const char* k : {"task", "name", "value"}) {
        if (!p[k].present()) p.fail(std::string("missing '") + k + "'");
      }
      ev.param_src = p.src;
      ev.target = read_string(p["task"]);
      ev.param = read_string(p["name"]);
      ev.value = read_double(p["value"]);
      bool found = ev.target == "plant";
      for (const auto& t : s.tasks) found = found || t.instance == ev.target;
      if (!found) p["task"].fail("no task named '" + ev.target + "'");
    }
    s.timeline.push_back(std::move(ev));
  }
  std::stable_sort(s.timeline.begin(), s.timeline.end(),
                   [](const TimelineEvent& a, const TimelineEvent& b) { return a.at < b.at; });
}

void read_record(const ConfigNode& rec, RecordConfig& r) {
  r.src = rec.src;
  r.rate_src = rec["rate"].present() ? rec["rate"].src : rec.src.child("rate");
  if (!rec.present()) return;
  check_keys(rec, {"rate", "signals", "enabled"});
  if (rec["rate"].present()) r.rate_hz = read_positive(rec["rate"]);
  if (rec["enabled"].present()) r.enabled = read_bool(rec["enabled"]);
  if (const ConfigNode& sig = rec["signals"]; sig.present()) {
    if (!sig.is_list()) sig.fail("expected a list of signal names");
    for (const auto& item : sig.items) r.signals.push_back({read_string(item), item.src});
  }
}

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
void read_ros2(const ConfigNode& n, Ros2Config& r) {
  if (!n.is_map()) {
    r.enabled = read_bool(n);
    return;
  }
  check_keys(n, {"enabled", "clock", "prefix", "frames"});
  r.enabled = n["enabled"].present() ? read_bool(n["enabled"]) : true;
  if (n["clock"].present()) r.clock = read_bool(n["clock"]);
  if (n["prefix"].present()) {
    r.prefix = read_string(n["prefix"]);
    if (!ros2_name_ok(r.prefix)) {
      n["prefix"].fail("'" + r.prefix + "' is not a ROS 2 name: '/' then tokens of letters, digits and '_' "
                       "separated by '/', none starting with a digit, no trailing '/' (e.g. /uav1/omniexec)");
    }
  }
  const ConfigNode& f = n["frames"];
  if (f.present()) {
    if (!f.is_map()) f.fail("expected a map {world, body, joystick}");
    check_keys(f, {"world", "body", "joystick"});
    for (auto [key, dest] : {std::pair{"world", &r.world_frame}, std::pair{"body", &r.body_frame},
                             std::pair{"joystick", &r.joystick_frame}}) {
      if (!f[key].present()) continue;
      *dest = read_string(f[key]);
      const bool space = dest->find_first_of(" \t\n\r") != std::string::npos;
      if (dest->empty() || (*dest)[0] == '/' || space) {
        f[key].fail("'" + *dest + "' is not a frame id: non-empty, no spaces, no leading '/' (tf2's rule)");
      }
    }
  }
  if (r.clock && !r.enabled) n["clock"].fail("needs the mirrors on (dds.ros2.enabled: true)");
}

// dds: {enabled, domain, topics: {name: {signal, rate}}, config, ...}
void read_dds(const ConfigNode& dn, const std::string& path, DdsConfig& d) {
  if (dn.present()) {
    if (!dn.is_map()) dn.fail("expected a map {enabled, domain, topics, config}");
    check_keys(dn, {"enabled", "domain", "topics", "config", "wait_for_readers", "wait_timeout", "ros2", "vehicle_id"});
    if (dn["vehicle_id"].present()) {
      // The vehicle's topics: omniexec/<id>/... (omniexec/dds_pairing.hpp has the same rule).
      d.vehicle_id = read_string(dn["vehicle_id"]);
      bool ok = d.vehicle_id.size() <= 32 && d.vehicle_id != "joystick";
      for (char c : d.vehicle_id) {
        ok = ok && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_');
      }
      if (!ok) {
        dn["vehicle_id"].fail("'" + d.vehicle_id + "' is not a vehicle id: 1 to 32 letters, digits or '_' (not "
                              "'joystick'), or empty for the default topic names");
      }
    }
    if (dn["ros2"].present()) read_ros2(dn["ros2"], d.ros2);
    if (dn["wait_for_readers"].present()) {
      d.wait_for_readers = read_int(dn["wait_for_readers"]);
      if (d.wait_for_readers < 0) dn["wait_for_readers"].fail("must be >= 0");
    }
    if (dn["wait_timeout"].present()) d.wait_timeout_s = read_positive(dn["wait_timeout"]);
    d.where = dn.src.where;
    d.enabled = true;
    if (dn["enabled"].present()) d.enabled = read_bool(dn["enabled"]);
    if (dn["domain"].present()) {
      d.domain = read_int(dn["domain"]);
      if (d.domain < 0 || d.domain > 230) {
        dn["domain"].fail("domain " + std::to_string(d.domain) + " is outside [0, 230]");
      }
    }
    if (dn["config"].present()) {
      fs::path cp(read_string(dn["config"]));
      if (cp.is_relative()) cp = fs::path(path).parent_path() / cp;
      std::error_code aec;
      d.config = fs::absolute(cp, aec).lexically_normal().string();  // file:// needs an absolute path
      std::error_code ec;
      if (!fs::exists(d.config, ec)) dn["config"].fail("DDS configuration file '" + d.config + "' does not exist");
    }
    if (const ConfigNode& tn = dn["topics"]; tn.present()) {
      if (!tn.is_map()) tn.fail("expected a map name: {signal: ..., rate: ...}");
      for (const auto& kv : tn.entries) {
        DdsTopicConfig t;
        t.name = kv.key;
        t.key = kv.value.src.key;
        t.where = kv.value.src.where;
        if (t.name.empty() || t.name.find_first_of("/ .") != std::string::npos || t.name == "events") {
          kv.key_src.fail("invalid or reserved topic name '" + t.name + "'");
        }
        check_keys(kv.value, {"signal", "rate"});
        t.signal = t.name;
        if (kv.value["signal"].present()) t.signal = read_string(kv.value["signal"]);
        if (kv.value["rate"].present()) t.rate_hz = read_positive(kv.value["rate"]);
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

Stat read_stat(const ConfigNode& n, bool timing) {
  const std::string v = read_string(n);
  if (timing) {
    if (v == "p50") return Stat::kP50;
    if (v == "p99") return Stat::kP99;
    if (v == "p99.9") return Stat::kP999;
    if (v == "max") return Stat::kTimingMax;
    if (v == "mean") return Stat::kTimingMean;
    if (v == "count") return Stat::kCount;
    n.fail("unknown stat '" + v + "' (use p50, p99, p99.9, max, mean or count)");
  }
  for (Stat s : {Stat::kFinal, Stat::kMax, Stat::kMin, Stat::kMean, Stat::kRms, Stat::kMaxAbs, Stat::kSettlingTime}) {
    if (v == to_string(s)) return s;
  }
  n.fail("unknown stat '" + v + "' (use final, max, min, mean, rms, max_abs or settling_time)");
}

ExpectationConfig read_expectation(const ConfigNode& n, bool bounded, double duration,
                                   std::vector<std::string>& warnings) {
  ExpectationConfig e;
  e.src = n.src;
  if (bounded) {
    check_keys(n, {"name", "metric", "timing", "stat", "window", "band", "below", "above"});
  } else {
    check_keys(n, {"name", "metric", "timing", "stat", "window", "band"});
  }
  if (n["metric"].present() == n["timing"].present()) {
    n.fail("give exactly one of 'metric' (an expression, e.g. norm(state.p_WB)) or 'timing' "
           "(wakeup, tick, plant, a task name, deadline_misses or skipped_releases)");
  }
  if (n["metric"].present()) {
    e.metric = read_string(n["metric"]);
    e.metric_src = n["metric"].src;
  } else {
    e.timing = read_string(n["timing"]);
    e.metric_src = n["timing"].src;
    e.stat = Stat::kP99;
    e.timing_source = e.timing == "wakeup"             ? TimingSource::kWakeup
                      : e.timing == "tick"             ? TimingSource::kTick
                      : e.timing == "plant"            ? TimingSource::kPlant
                      : e.timing == "deadline_misses"  ? TimingSource::kDeadlineMisses
                      : e.timing == "skipped_releases" ? TimingSource::kSkippedReleases
                                                       : TimingSource::kTask;  // checked against the tasks
  }
  e.name = n["name"].present() ? read_text(n["name"]) : (e.metric.empty() ? "timing " + e.timing : e.metric);
  if (n["stat"].present()) e.stat = read_stat(n["stat"], !e.timing.empty());
  // settling_time: the time from the window's start after which |value| stays <= band.
  if (e.stat == Stat::kSettlingTime) {
    if (!n["band"].present()) {
      n["stat"].fail("stat settling_time needs 'band: x' (|value| <= x counts as settled, in the metric's units)");
    }
    e.band = read_double(n["band"]);
    if (!std::isfinite(e.band) || e.band < 0) n["band"].fail("band " + format_double(e.band) + " must be finite and >= 0");
  } else if (n["band"].present()) {
    n["band"].fail(std::string("'band' is only for stat settling_time (this one is '") + to_string(e.stat) + "')");
  }
  e.t0 = 0;
  e.t1 = duration;
  if (!e.timing.empty() && n["window"].present()) {
    n["window"].fail("a timing expectation covers the whole run: it takes no window");
  }
  if (e.timing_source == TimingSource::kDeadlineMisses || e.timing_source == TimingSource::kSkippedReleases) {
    if (n["stat"].present()) n["stat"].fail("'" + e.timing + "' is a count: it takes no stat");
    e.stat = Stat::kCount;
  }
  if (const ConfigNode& wn = n["window"]; wn.present()) {
    auto w = read_doubles(wn);
    if (w.size() != 2 || !(w[0] <= w[1]) || w[0] < 0) wn.fail("expected [t_start, t_end] in s with 0 <= t_start <= t_end");
    e.t0 = w[0];
    e.t1 = w[1];
    if (w[1] > duration + 1e-9) {
      e.t1 = duration;
      warnings.push_back(wn.src.where + ": window [" + format_double(w[0]) + ", " + format_double(w[1]) +
                         "] s ends after the run (" + format_double(duration) + " s)" +
                         (w[0] > duration ? ": it holds no sample and the expectation fails" : ": cut to the end"));
      if (w[0] > duration) e.t0 = w[0];
    }
  }
  if (bounded) {
    const bool below = n["below"].present();
    const bool above = n["above"].present();
    if (below == above) n.fail("give exactly one bound: 'below: x' or 'above: x'");
    e.bound = below ? ExpectationConfig::Bound::kBelow : ExpectationConfig::Bound::kAbove;
    e.limit = read_double(below ? n["below"] : n["above"]);
  }
  return e;
}

void read_expectations(const ConfigNode& r, Scenario& s) {
  for (const char* section : {"expect", "metrics"}) {
    const ConfigNode& list = r[section];
    if (!list.present()) continue;
    if (!list.is_list()) list.fail("expected a list");
    const bool bounded = std::string(section) == "expect";
    for (const auto& item : list.items) {
      (bounded ? s.expectations : s.metrics).push_back(read_expectation(item, bounded, s.duration, s.warnings));
    }
  }
}

// Names of derived values, tables and plots: they name columns and files.
bool word_ok(const std::string& n) {
  return !n.empty() && std::all_of(n.begin(), n.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

void read_derived(const ConfigNode& d, Scenario& s) {
  if (!d.present()) return;
  if (!d.is_map()) d.fail("expected a map name: expression (or name: {expr: ..., unit: ...})");
  for (const auto& kv : d.entries) {
    DerivedConfig dc;
    dc.name = kv.key;
    dc.src = kv.value.src;
    if (!word_ok(dc.name)) kv.key_src.fail("a derived name is letters, digits and '_'");
    if (kv.value.is_map()) {
      check_keys(kv.value, {"expr", "unit"});
      if (!kv.value["expr"].present()) kv.value.fail("missing 'expr'");
      dc.expr = read_string(kv.value["expr"]);
      if (kv.value["unit"].present()) dc.unit = read_text(kv.value["unit"]);
    } else {
      dc.expr = read_string(kv.value);
    }
    s.derived.push_back(std::move(dc));
  }
}

// stop_if: a list of conditions, each "expression" or {name, when, after}.
void read_stop_if(const ConfigNode& list, Scenario& s) {
  if (!list.present()) return;
  if (!list.is_list()) list.fail("expected a list of conditions (\"expression\" or {name: ..., when: ..., after: s})");
  for (std::size_t i = 0; i < list.items.size(); ++i) {
    const ConfigNode& item = list.items[i];
    StopCondition c;
    c.src = item.src;
    c.name = "stop_if_" + std::to_string(i);
    if (item.is_map()) {
      check_keys(item, {"name", "when", "after"});
      if (!item["when"].present()) item.fail("missing 'when' (the condition, e.g. norm(state.p_WB) > 50)");
      if (item["name"].present()) {
        c.name = read_string(item["name"]);
        if (!word_ok(c.name)) item["name"].fail("a stop condition's name is letters, digits and '_'");
      }
      c.when = read_text(item["when"]);
      c.when_src = item["when"].src;
      if (item["after"].present()) {
        c.after = read_double(item["after"]);
        if (!(c.after >= 0 && c.after <= s.duration)) {
          item["after"].fail("after = " + format_double(c.after) + " s is outside the run [0, " +
                             format_double(s.duration) + "] s");
        }
      }
    } else {
      c.when = read_text(item);
      c.when_src = item.src;
    }
    for (const auto& other : s.stop_if) {
      if (other.name == c.name) item.fail("a second stop condition named '" + c.name + "'");
    }
    s.stop_if.push_back(std::move(c));
  }
}

std::string cell_name(const TableConfig& t, const std::string& row, const std::string& col) {
  std::string name = t.cell;
  for (auto [pat, val] : {std::pair<std::string, std::string>{"{row}", row}, {"{column}", col}}) {
    for (auto pos = name.find(pat); pos != std::string::npos; pos = name.find(pat)) name.replace(pos, pat.size(), val);
  }
  return name;
}

void read_tables(const ConfigNode& list, Scenario& s) {
  if (!list.present()) return;
  if (!list.is_list()) list.fail("expected a list of tables");
  std::vector<std::string> metric_names;
  for (const auto& e : s.expectations) metric_names.push_back(e.name);
  for (const auto& e : s.metrics) metric_names.push_back(e.name);
  for (const ConfigNode& t : list.items) {
    TableConfig tc;
    tc.src = t.src;
    check_keys(t, {"name", "title", "rows", "columns", "cell", "format"});
    for (const char* k : {"name", "rows", "columns", "cell"}) {
      if (!t[k].present()) t.fail(std::string("missing '") + k + "'");
    }
    tc.name = read_string(t["name"]);
    if (!word_ok(tc.name)) t["name"].fail("a table name is letters, digits and '_' (it names the files)");
    if (t["title"].present()) tc.title = read_text(t["title"]);
    if (t["format"].present()) {
      tc.format = read_string(t["format"]);
      if (tc.format.size() < 2 || tc.format[0] != '%' || tc.format.find('%', 1) != std::string::npos ||
          std::string("eEfgG").find(tc.format.back()) == std::string::npos) {
        t["format"].fail("a printf format for one double, e.g. %.3f or %.4g");
      }
    }
    tc.cell = read_string(t["cell"]);
    for (const char* k : {"rows", "columns"}) {
      if (!t[k].is_list()) t[k].fail("expected a list of names");
      for (const auto& item : t[k].items) (std::string(k) == "rows" ? tc.rows : tc.columns).push_back(read_text(item));
    }
    for (const auto& row : tc.rows) {
      for (const auto& col : tc.columns) {
        const std::string name = cell_name(tc, row, col);
        if (std::find(metric_names.begin(), metric_names.end(), name) == metric_names.end()) {
          t["cell"].fail("cell (" + row + ", " + col + ") names '" + name + "', which is no metric or expectation");
        }
      }
    }
    s.tables.push_back(std::move(tc));
  }
}

void read_plots(const ConfigNode& list, Scenario& s) {
  if (!list.present()) return;
  if (!list.is_list()) list.fail("expected a list of plots");
  for (const ConfigNode& p : list.items) {
    PlotConfig pc;
    pc.src = p.src;
    check_keys(p, {"name", "title", "ylabel", "window", "series"});
    if (!p["name"].present()) p.fail("missing 'name'");
    pc.name = read_string(p["name"]);
    if (!word_ok(pc.name)) p["name"].fail("a plot name is letters, digits and '_' (it names the file)");
    if (p["title"].present()) pc.title = read_text(p["title"]);
    if (p["ylabel"].present()) pc.ylabel = read_text(p["ylabel"]);
    if (const ConfigNode& wn = p["window"]; wn.present()) {
      auto w = read_doubles(wn);
      if (w.size() != 2 || !(w[0] < w[1]) || w[0] < 0) wn.fail("expected [t_start, t_end] in s with 0 <= t_start < t_end");
      pc.t0 = w[0];
      pc.t1 = w[1];
    }
    const ConfigNode& series = p["series"];
    if (!series.is_list() || series.size() == 0) {
      p.fail_at("series", "expected a list of series {column: ..., style: ..., label: ...}");
    }
    for (const ConfigNode& sn : series.items) {
      check_keys(sn, {"column", "style", "label"});
      PlotConfig::Series se;
      if (!sn["column"].present()) sn.fail("missing 'column'");
      se.column = read_string(sn["column"]);
      se.column_src = sn["column"].src;
      if (sn["style"].present()) se.style = read_choice(sn["style"], {"solid", "dotted", "dashed", "points"}, "style");
      se.label = sn["label"].present() ? read_text(sn["label"]) : se.column;
      pc.series.push_back(std::move(se));
    }
    s.plots.push_back(std::move(pc));
  }
}

}  // namespace

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  Scenario s;
  s.file = path;
  const ConfigNode r = load_config_with_overrides(path, "scenario", overrides);
  check_keys(r, {"name", "description", "duration", "seed", "rate", "clock", "require_realtime", "expect_faults", "realtime",
                 "vehicle", "model", "derived", "tables", "plots", "initial_state", "plant", "signals", "tasks",
                 "timeline", "record", "expect", "metrics", "dds", "stop_if"});
  read_header(r, s);
  read_realtime(r["realtime"], s.realtime);
  read_vehicle(r["vehicle"], path, s);
  read_model(r["model"], path, s);
  s.initial_state.q_WB[0] = 1.0;
  for (const auto& a : read_field_map(r["initial_state"], "initial_state", SignalType::State)) {
    const FieldInfo* f = find_field(signal_type_info(SignalType::State), a.field);
    double* base = reinterpret_cast<double*>(&s.initial_state) + f->offset + a.first;
    std::copy(a.values.begin(), a.values.end(), base);
  }
  if (!r["plant"].present()) r.fail_at("plant", "missing (the plant plugin, e.g. plant: msd)");
  s.plant = read_plugin(r["plant"], "plant", true);
  s.plant.rate_hz = s.rate_hz;
  read_signals(r["signals"], s);
  read_tasks(r["tasks"], s);
  read_timeline(r["timeline"], s);
  read_record(r["record"], s.record);
  read_dds(r["dds"], path, s.dds);
  read_expectations(r, s);
  read_derived(r["derived"], s);
  read_stop_if(r["stop_if"], s);
  read_tables(r["tables"], s);
  read_plots(r["plots"], s);
  return s;
}

}  // namespace omniexec
