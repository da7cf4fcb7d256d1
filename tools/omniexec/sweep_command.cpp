// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// `omniexec sweep SWEEP.yaml` (docs/sweeps.md). The sweep file:
//
//   name: servo_lag_vs_k_yaw
//   scenarios: [../yaw_step.yaml, ../hover_wind.yaml]  # relative to this file
//   set: {duration: 10}            # optional, every run
//   grid:                          # cartesian product, first axis slowest
//     - name: servo_lag            # an axis of labelled value sets
//       values:
//         - {label: none, set: {plant.params.servo_dead_time: 0}}
//     - name: k_yaw                # an axis of one key's values
//       key: tasks.allocator.params.k_yaw
//       values: [0, 0.5, 1]
//   list:                          # instead of (or after) grid: explicit runs
//     - {label: pd, set: {tasks.controller.plugin: pd_geometric}}
//   metrics: [yaw_rate_rms]        # metric or expectation names of the summaries,
//                                  # or timing.<task>.<mean_ns|p50_ns|p99_ns|p999_ns|max_ns|count>
//   jobs: 2                        # parallel runs (default: the core count)
//
// Each run is this binary's `run SCENARIO --quiet --out OUT/runs/NNN --set ...`
// in its own process (stdout/stderr in the run folder). A failed run is a
// row with its exit code and error, never a lost sweep.
#include "sweep_command.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include <vector>

#include "omniexec/format.hpp"
#include "commands.hpp"
#include "scenario.hpp"   // file_name_ok
#include "yaml_reader.hpp"  // read_config_text

namespace omniexec::cli {
namespace fs = std::filesystem;

namespace {

struct Variation {
  std::string label;
  std::vector<std::string> sets;  // key=value
};

struct Axis {
  std::string name;
  std::vector<Variation> values;
};

struct RunSpec {
  int id = 0;
  std::string scenario;               // path
  std::string scenario_label;
  std::vector<std::string> labels;    // one per axis (or the list label)
  std::vector<std::string> sets;
  fs::path dir;
  pid_t pid = -1;
  int code = -1;
  bool ok = false;
  std::string error;
  std::map<std::string, double> values;
};

struct SweepError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string where(const std::string& file, const YAML::Node& n) {
  return file + ":" + std::to_string(n.Mark().line + 1) + ":" + std::to_string(n.Mark().column + 1);
}

std::string flow(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

std::vector<std::string> sets_of(const std::string& file, const YAML::Node& map, const std::string& key) {
  std::vector<std::string> out;
  if (!map) return out;
  if (!map.IsMap()) throw SweepError(where(file, map) + ": " + key + ": expected a map of key.path: value");
  for (const auto& kv : map) out.push_back(kv.first.as<std::string>() + "=" + flow(kv.second));
  return out;
}

Variation variation(const std::string& file, const YAML::Node& v, const std::string& key) {
  if (!v.IsMap() || !v["set"]) throw SweepError(where(file, v) + ": " + key + ": expected {label: ..., set: {...}}");
  Variation out;
  out.label = v["label"] ? v["label"].as<std::string>() : flow(v["set"]);
  out.sets = sets_of(file, v["set"], key + ".set");
  return out;
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

std::string md_cell(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '|' ? std::string("\\|") : c == '\n' ? std::string(" ") : std::string(1, c);
  return o;
}

std::string last_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

pid_t spawn(const std::string& self, RunSpec& r) {
  std::vector<std::string> args{self, "run", r.scenario, "--quiet", "--out", r.dir.string()};
  for (const auto& s : r.sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  std::error_code ec;
  fs::create_directories(r.dir, ec);
  {
    std::ofstream cmd(r.dir / "command.txt");
    for (const auto& a : args) cmd << a << "\n";
  }
  const pid_t pid = fork();
  if (pid == 0) {
    const int out = ::open((r.dir / "stdout.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open((r.dir / "stderr.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out >= 0) dup2(out, 1);
    if (err >= 0) dup2(err, 2);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(self.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

void collect(RunSpec& r, int status) {
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  const fs::path summary = r.dir / "summary.json";
  if (fs::exists(summary)) {
    try {
      const YAML::Node j = YAML::LoadFile(summary.string());
      r.ok = j["ok"] && j["ok"].as<bool>();
      if (j["error"] && !j["error"].IsNull()) r.error = j["error"].as<std::string>();
      for (const char* list : {"expectations", "metrics"}) {
        for (const auto& e : j[list]) {
          if (e["name"] && e["measured"] && e["measured"].IsScalar()) {
            try {
              r.values[e["name"].as<std::string>()] = e["measured"].as<double>();
            } catch (const YAML::Exception&) {
              r.values[e["name"].as<std::string>()] = std::nan("");
            }
          }
        }
        if (std::string(list) == "expectations" && !r.ok && r.error.empty()) {
          for (const auto& e : j[list]) {
            if (e["pass"] && !e["pass"].as<bool>()) {
              r.error += (r.error.empty() ? "failed: " : ", ") + e["name"].as<std::string>();
            }
          }
        }
      }
      // Per-task compute time: timing.<task>.<mean_ns|p50_ns|p99_ns|p999_ns|max_ns|count>.
      if (j["timing"] && j["timing"].IsMap()) {
        for (const auto& t : j["timing"]) {
          if (!t.second.IsMap()) continue;
          for (const auto& kv : t.second) {
            if (!kv.second.IsScalar()) continue;
            try {
              r.values["timing." + t.first.as<std::string>() + "." + kv.first.as<std::string>()] =
                  kv.second.as<double>();
            } catch (const YAML::Exception&) {
            }
          }
        }
      }
    } catch (const YAML::Exception& e) {
      r.error = "unreadable summary.json: " + e.msg;
    }
  }
  if (r.code != 0 && r.code != 1 && r.error.empty()) r.error = last_line(slurp(r.dir / "stderr.txt"));
  if (r.code != 0 && r.error.empty()) r.error = "exit code " + std::to_string(r.code);
}

}  // namespace

int sweep(const SweepArgs& args) {
  std::string name;
  std::vector<Axis> axes;
  std::vector<Variation> list;
  std::vector<std::string> common;
  std::vector<std::pair<std::string, std::string>> scenarios;  // path, label
  std::vector<std::string> metrics;
  int jobs = args.jobs;
  try {
    YAML::Node root;
    try {
      root = YAML::Load(read_config_text(args.file, "sweep file"));  // regular, bounded
    } catch (const YAML::Exception& e) {
      throw SweepError(args.file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                       ": " + e.msg);
    }
    if (!root.IsMap()) throw SweepError(args.file + ":1:1: a sweep file is a YAML map");
    for (const auto& kv : root) {
      const std::string k = kv.first.as<std::string>();
      if (k != "name" && k != "description" && k != "scenarios" && k != "scenario" && k != "set" &&
          k != "grid" && k != "list" && k != "metrics" && k != "jobs") {
        throw SweepError(where(args.file, kv.first) + ": unknown key '" + k +
                         "' (name, description, scenario(s), set, grid, list, metrics, jobs)");
      }
    }
    name = root["name"] ? root["name"].as<std::string>() : fs::path(args.file).stem().string();
    if (!file_name_ok(name)) {
      throw SweepError(where(args.file, root["name"] ? root["name"] : root) + ": '" + name +
                       "' is not a valid sweep name: 1 to 64 of A-Z a-z 0-9 _ - . (not starting with '.' or "
                       "'-'), as it names the output folder");
    }
    const fs::path base = fs::path(args.file).parent_path();
    YAML::Node sc = root["scenarios"] ? root["scenarios"] : root["scenario"];
    if (!sc) throw SweepError(args.file + ": no 'scenarios' (a list of scenario files)");
    if (sc.IsScalar()) {
      YAML::Node l;
      l.push_back(sc);
      sc = l;
    }
    for (const auto& s : sc) {
      const fs::path p = base / s.as<std::string>();
      if (!fs::exists(p)) throw SweepError(where(args.file, s) + ": scenario '" + p.string() + "' does not exist");
      scenarios.emplace_back(p.string(), fs::path(s.as<std::string>()).stem().string());
    }
    common = sets_of(args.file, root["set"], "set");
    for (const auto& a : root["grid"]) {
      Axis axis;
      if (!a["name"] || !a["values"] || !a["values"].IsSequence() || a["values"].size() == 0) {
        throw SweepError(where(args.file, a) + ": grid: each axis needs a name and a non-empty values list");
      }
      axis.name = a["name"].as<std::string>();
      for (const auto& v : a["values"]) {
        if (a["key"]) {
          axis.values.push_back({flow(v), {a["key"].as<std::string>() + "=" + flow(v)}});
        } else {
          axis.values.push_back(variation(args.file, v, "grid." + axis.name));
        }
      }
      axes.push_back(axis);
    }
    for (const auto& v : root["list"]) list.push_back(variation(args.file, v, "list"));
    for (const auto& m : root["metrics"]) metrics.push_back(m.as<std::string>());
    if (jobs <= 0 && root["jobs"]) jobs = root["jobs"].as<int>();
  } catch (const YAML::Exception& e) {  // a value of the wrong kind (a list for a name, ...)
    std::fprintf(stderr, "omniexec: sweep: %s:%d:%d: %s\n", args.file.c_str(), e.mark.line + 1, e.mark.column + 1,
                 e.msg.c_str());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "omniexec: sweep: %s\n", e.what());
    return kExitBadInput;
  }
  if (jobs <= 0) jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const fs::path out = args.out.empty() ? fs::path("out") / name : fs::path(args.out);

  // The runs: scenarios x grid (cartesian), then scenarios x list.
  std::vector<RunSpec> runs;
  auto add = [&](const std::pair<std::string, std::string>& s, std::vector<std::string> labels,
                 std::vector<std::string> sets) {
    RunSpec r;
    r.id = static_cast<int>(runs.size());
    r.scenario = s.first;
    r.scenario_label = s.second;
    r.labels = std::move(labels);
    r.sets = common;
    r.sets.insert(r.sets.end(), sets.begin(), sets.end());
    char buf[16];
    std::snprintf(buf, sizeof buf, "%03d", r.id);
    r.dir = out / "runs" / buf;
    runs.push_back(std::move(r));
  };
  for (const auto& s : scenarios) {
    if (!axes.empty()) {
      std::vector<std::size_t> idx(axes.size(), 0);
      while (true) {
        std::vector<std::string> labels, sets;
        for (std::size_t a = 0; a < axes.size(); ++a) {
          labels.push_back(axes[a].values[idx[a]].label);
          sets.insert(sets.end(), axes[a].values[idx[a]].sets.begin(), axes[a].values[idx[a]].sets.end());
        }
        add(s, labels, sets);
        std::size_t a = axes.size();
        while (a > 0 && ++idx[a - 1] == axes[a - 1].values.size()) idx[--a] = 0;
        if (a == 0) break;
      }
    }
    for (const auto& v : list) add(s, {v.label}, v.sets);
    if (axes.empty() && list.empty()) add(s, {}, {});
  }

  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const bool tty = isatty(1);
  std::size_t next = 0, done = 0, running = 0;
  std::map<pid_t, std::size_t> by_pid;
  std::printf("omniexec: sweep %s: %zu runs, %d in parallel, into %s\n", name.c_str(), runs.size(), jobs,
              out.c_str());
  std::fflush(stdout);
  while (done < runs.size()) {
    while (running < static_cast<std::size_t>(jobs) && next < runs.size()) {
      RunSpec& r = runs[next];
      r.pid = spawn(self, r);
      if (r.pid < 0) {
        r.code = 127;
        r.error = "fork failed";
        ++done;
      } else {
        by_pid[r.pid] = next;
        ++running;
      }
      ++next;
    }
    if (running == 0) continue;
    int status = 0;
    pid_t pid = -1;
    // Wait for one of our own children (each by id).
    do {
      for (auto it = by_pid.begin(); it != by_pid.end(); ++it) {
        const pid_t p = waitpid(it->first, &status, WNOHANG);
        if (p == it->first) {
          pid = p;
          break;
        }
      }
      if (pid < 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    } while (pid < 0);
    RunSpec& r = runs[by_pid[pid]];
    by_pid.erase(pid);
    --running;
    ++done;
    collect(r, status);
    std::string label = r.scenario_label;
    for (const auto& l : r.labels) label += " " + l;
    if (tty) {
      const int width = 30;
      const int filled = static_cast<int>(width * done / runs.size());
      std::printf("\r[%s%s] %zu/%zu %-50.50s", std::string(filled, '#').c_str(),
                  std::string(width - filled, ' ').c_str(), done, runs.size(), label.c_str());
      if (done == runs.size()) std::printf("\n");
    } else {
      std::printf("sweep: %zu/%zu %s: %s%s\n", done, runs.size(), label.c_str(),
                  r.ok ? "ok" : (r.code == 1 ? "failed" : "error"),
                  r.error.empty() ? "" : (" (" + r.error + ")").c_str());
    }
    std::fflush(stdout);
  }

  // The table.
  std::vector<std::string> header{"run", "scenario"};
  if (!axes.empty()) {
    for (const auto& a : axes) header.push_back(a.name);
  } else if (!list.empty()) {
    header.push_back("variation");
  }
  header.push_back("exit");
  header.push_back("ok");
  for (const auto& m : metrics) header.push_back(m);
  header.push_back("error");
  std::ostringstream csv, md;
  md << "# sweep " << name << "\n\n|";
  for (std::size_t i = 0; i < header.size(); ++i) {
    csv << (i ? "," : "") << csv_cell(header[i]);
    md << " " << md_cell(header[i]) << " |";
  }
  csv << "\n";
  md << "\n|";
  for (std::size_t i = 0; i < header.size(); ++i) md << "---|";
  md << "\n";
  int failed = 0;
  for (const auto& r : runs) {
    std::vector<std::string> row{r.dir.filename().string(), r.scenario_label};
    for (const auto& l : r.labels) row.push_back(l);
    while (row.size() < header.size() - metrics.size() - 3) row.push_back("");
    row.push_back(std::to_string(r.code));
    row.push_back(r.ok ? "true" : "false");
    for (const auto& m : metrics) {
      const auto it = r.values.find(m);
      row.push_back(it == r.values.end() ? "" : format_double(it->second));
    }
    row.push_back(r.error);
    if (!r.ok) ++failed;
    md << "|";
    for (std::size_t i = 0; i < row.size(); ++i) {
      csv << (i ? "," : "") << csv_cell(row[i]);
      std::string cell = row[i];
      if (i >= header.size() - metrics.size() - 1 && i < header.size() - 1 && !cell.empty()) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.4g", std::stod(cell));
        cell = buf;
      }
      md << " " << md_cell(cell) << " |";
    }
    csv << "\n";
    md << "\n";
  }
  std::string error;
  if (!write_file_atomic(out / "results.csv", csv.str(), error) ||
      !write_file_atomic(out / "results.md", md.str(), error)) {
    std::fprintf(stderr, "omniexec: sweep: %s\n", error.c_str());
    return kExitFailed;
  }
  std::printf("omniexec: sweep %s: %zu runs, %d not ok; wrote %s and %s\n", name.c_str(), runs.size(), failed,
              (out / "results.csv").c_str(), (out / "results.md").c_str());
  return failed ? kExitFailed : kExitOk;
}

}  // namespace omniexec::cli
