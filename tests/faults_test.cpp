// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Faults and hostile input, through the real binary (issue 13): a full disk
// or a file size limit never hangs a run or lets it say ok; scenario text
// never reaches a shell; non-finite values stop the run at their tick;
// names cannot become paths; the tick count cannot overflow; messages name
// the file that was read and what chose it; FIFOs and huge files are
// refused; a plugin that someone else could have planted is never opened.
#include <sys/mount.h>
#include <sys/stat.h>

#include <cstring>
#include <tuple>

#include "support.hpp"

namespace omniexec {
namespace {

namespace fs = std::filesystem;

std::string relay_scenario(const std::string& extra = "", const std::string& plant_params = "") {
  return "name: faults\nduration: 0.5\nrate: 1000\nseed: 7\n"
         "plant: {plugin: integrator, remap: {u: rate_cmd}" + plant_params + "}\n"
         "signals:\n  v: {type: scalar, init: {value: 1}}\n"
         "tasks:\n"
         "  a: {plugin: relay, params: {mass: 1}, remap: {in: v, out: rate_cmd, steps: sa}}\n"
         "record: {rate: 1000}\n" + extra;
}

// A tmpfs of `bytes` mounted at `dir` for as long as the object lives;
// mounted() is false where the test may not mount (not root, no namespace).
class Tmpfs {
 public:
  Tmpfs(const fs::path& dir, std::size_t bytes) : dir_(dir) {
    fs::create_directories(dir);
    const std::string opts = "size=" + std::to_string(bytes);
    mounted_ = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, opts.c_str()) == 0;
  }
  ~Tmpfs() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }

 private:
  fs::path dir_;
  bool mounted_ = false;
};

std::vector<std::string> files_named(const fs::path& dir, const std::string& suffix) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    if (f.size() >= suffix.size() && f.compare(f.size() - suffix.size(), suffix.size(), suffix) == 0) {
      out.push_back(e.path().string());
    }
  }
  return out;
}

// What every run must leave, whatever failed: log.csv of whole rows only,
// no temporary file; a summary (when it could be written) that says ok only
// when every output is there and complete, counts the rows in the file, and
// names every output it could not write. Returns whether the summary says ok.
bool expect_honest_outputs(const fs::path& out, const test::CliResult& r, bool with_plots) {
  EXPECT_TRUE(files_named(out, ".tmp").empty()) << "a temporary file survived";
  std::size_t rows = 0;
  if (fs::exists(out / "log.csv")) rows = test::check_csv_complete(test::read_file(out / "log.csv"));
  if (!fs::exists(out / "summary.json")) {
    EXPECT_EQ(r.code, 1) << "no summary.json, yet exit " << r.code << "\n" << r.err;
    return false;
  }
  const YAML::Node j = YAML::LoadFile((out / "summary.json").string());
  EXPECT_EQ(j["log"]["rows"].as<std::size_t>(), rows) << "log.rows does not count the rows in log.csv";
  const bool ok = j["ok"].as<bool>();
  EXPECT_EQ(ok, r.code == 0) << r.err;
  if (ok) {
    EXPECT_EQ(j["errors"].size(), 0u);
    EXPECT_TRUE(fs::exists(out / "report.html"));
    if (with_plots) {
      for (const auto& png : files_named(out / "plots", ".png")) {
        EXPECT_EQ(test::png_problem(test::read_file(png), 1000, 520), "") << png;
      }
      EXPECT_FALSE(files_named(out / "plots", ".png").empty());
    }
  } else {
    EXPECT_GT(j["errors"].size(), 0u) << "not ok, but no error named";
  }
  return ok;
}

TEST(Faults, FullDiskEndsTheRunAtOnceWithTheSystemsReason) {
  const auto dir = test::temp_dir("faults_full_disk");
  Tmpfs disk(dir / "mnt", 200 * 1024);
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root): " << std::strerror(errno);
  for (const auto& [scenario, extra] :
       std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"scenarios/single_axis.yaml", {}},
           {"scenarios/hover_step.yaml", {"--set", "duration=60", "--set", "record.rate=1000"}}}) {
    const fs::path out = dir / "mnt" / fs::path(scenario).stem();
    std::vector<std::string> args{"run", test::source_path(scenario), "--out", out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = test::run_cli_limited(args, 0, 120);
    ASSERT_NE(r.code, -2) << scenario << ": the run hung on the full disk";
    EXPECT_EQ(r.code, 1) << scenario << "\n" << r.err;
    EXPECT_NE(r.err.find("log.csv: No space left on device"), std::string::npos) << r.err;
    expect_honest_outputs(out, r, true);
    fs::remove_all(out);
  }
}

TEST(Faults, SignalsStillStopARunWaitingForAFullDisk) {
  // The writer thread has failed and the ring is full: SIGTERM must still end it.
  const auto dir = test::temp_dir("faults_full_disk_signal");
  Tmpfs disk(dir / "mnt", 64 * 1024);
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  const fs::path out = dir / "mnt" / "hs";
  const auto r = test::run_cli_limited({"run", test::source_path("scenarios/hover_step.yaml"), "--out", out.string(),
                                        "--set", "duration=600", "--set", "record.rate=1000", "--no-plots"},
                                       0, 120);
  ASSERT_NE(r.code, -2) << "hung";
  EXPECT_EQ(r.code, 1) << r.err;
  expect_honest_outputs(out, r, false);
}

TEST(Faults, EveryDiskSizeGivesAnHonestOutcome) {
  // From "the log does not fit" to "everything fits": each outcome is either
  // ok with every output complete, or not ok with the reason in summary.json
  // (when that could be written), and never a partial row or a .tmp file.
  const auto dir = test::temp_dir("faults_disk_sizes");
  int ok_runs = 0, failed_runs = 0;
  for (std::size_t kib : {300, 900, 1300, 1600, 1800, 2000, 2200, 2600, 3200, 8000}) {
    const fs::path mnt = dir / ("mnt" + std::to_string(kib));
    Tmpfs disk(mnt, kib * 1024);
    if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
    const fs::path out = mnt / "hs";
    const auto r = test::run_cli_limited({"run", test::source_path("scenarios/hover_step.yaml"), "--out", out.string()},
                                         0, 120);
    ASSERT_NE(r.code, -2) << kib << " KiB: hung";
    ASSERT_LE(r.code, 1) << kib << " KiB\n" << r.err;
    const bool ok = expect_honest_outputs(out, r, true);
    (ok ? ok_runs : failed_runs)++;
    std::printf("%zu KiB: exit %d%s\n", kib, r.code, ok ? "" : (", " + test::lines(r.err).front()).c_str());
  }
  // The sizes span both outcomes (else the test shows nothing).
  EXPECT_GT(ok_runs, 0);
  EXPECT_GT(failed_runs, 1);
}

TEST(Faults, FileSizeLimitKeepsWholeRowsAndCountsThem) {
  const auto dir = test::temp_dir("faults_fsize");
  const fs::path out = dir / "out";
  const auto r = test::run_cli_limited({"run", test::source_path("scenarios/hover_step.yaml"), "--out", out.string(),
                                        "--set", "record.rate=1000", "--no-plots"},
                                       300000, 120);
  ASSERT_NE(r.code, -2) << "hung";
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("log.csv: File too large"), std::string::npos) << r.err;
  EXPECT_FALSE(expect_honest_outputs(out, r, false));
  const YAML::Node j = YAML::LoadFile((out / "summary.json").string());
  EXPECT_NE(j["error"].as<std::string>().find("the log could not be written, run stopped at t = "), std::string::npos);
  EXPECT_GT(j["log"]["rows"].as<int>(), 50);
}

TEST(Faults, PlotTextWithControlCharactersIsRefusedAtLoad) {
  const auto dir = test::temp_dir("faults_plot_text");
  for (const std::string field : {"label", "title", "ylabel"}) {
    const std::string where = field == "label" ? "    series: [{column: x.value, label: \"a\\n!touch PWNED\\n\"}]\n"
                                               : "    " + field + ": \"a\\n!touch PWNED\\n\"\n"
                                                 "    series: [{column: x.value}]\n";
    const std::string s = test::write_file(dir / (field + ".yaml"), relay_scenario("plots:\n  - name: p\n" + where));
    const auto r = test::run_cli({"run", s, "--out", (dir / "out").string()});
    EXPECT_EQ(r.code, 2) << field << "\n" << r.err;
    EXPECT_NE(r.err.find(s + ":"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("holds a control character at offset 1"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
  EXPECT_TRUE(files_named(dir, "PWNED").empty());
}

TEST(Faults, PrintableScenarioTextAndOutputPathsNeverReachAShell) {
  // Every quote, backquote, macro and backslash gnuplot or sh could act on,
  // in plot text and in the --out path: the plot is drawn, nothing runs.
  const auto dir = test::temp_dir("faults_plot_quoting");
  const std::string hostile = "it's `touch PWNED1` @m \\\\ '); system('touch PWNED2'); print('";
  const std::string s = test::write_file(
      dir / "s.yaml",
      relay_scenario("plots:\n  - name: p\n    title: \"" + hostile + "\"\n    ylabel: \"$(touch PWNED3)\"\n"
                     "    series: [{column: x.value, label: \"" + hostile + "\"}]\n"));
  const fs::path out = dir / "o'ut \"$(touch PWNED4)` touch PWNED5`";
  const auto r = test::run_cli({"run", s, "--out", out.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(test::png_problem(test::read_file(out / "plots" / "p.png"), 1000, 520), "");
  EXPECT_TRUE(files_named(dir, "PWNED1").empty() && files_named(dir, "PWNED2").empty() &&
              files_named(dir, "PWNED3").empty() && files_named(dir, "PWNED4").empty() &&
              files_named(dir, "PWNED5").empty());
  for (const char* f : {"PWNED1", "PWNED2", "PWNED3", "PWNED4", "PWNED5"}) EXPECT_FALSE(fs::exists(f)) << f;
}

TEST(Faults, ScenarioNameIsOneSafeFileName) {
  const auto dir = test::temp_dir("faults_name");
  for (const std::string name : {"../../x", "/tmp/abs", "a/b", ".hidden", "-x", "\"a\\nb\"", "\"\""}) {
    const std::string text = relay_scenario();
    const std::string s = test::write_file(dir / "s.yaml", "name: " + name + text.substr(text.find('\n')));
    const auto r = test::run_cli({"run", s}, "faults_name");
    EXPECT_EQ(r.code, 2) << name << "\n" << r.err;
    EXPECT_NE(r.err.find(s + ":1:7: name: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("is not a valid scenario name"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(fs::path(OMNIEXEC_BINARY_DIR) / "tests" / "x"));
  EXPECT_FALSE(fs::exists("/tmp/abs"));
  // Through --set too, and the message then names the override.
  const std::string s = test::write_file(dir / "ok.yaml", relay_scenario());
  const auto r = test::run_cli({"run", s, "--set", "name=../up"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--set name=../up: name: '../up' is not a valid scenario name"), std::string::npos) << r.err;
}

TEST(Faults, DurationWhoseTickCountDoesNotFitIsRefused) {
  const auto dir = test::temp_dir("faults_duration");
  const std::string s = test::write_file(dir / "s.yaml", relay_scenario());
  for (const char* d : {"1e19", "9.3e15", "1e308", "0.0001"}) {
    const auto r = test::run_cli({"run", s, "--set", std::string("duration=") + d, "--out", (dir / "out").string()});
    EXPECT_EQ(r.code, 2) << d << "\n" << r.err;
    EXPECT_NE(r.err.find(std::string("--set duration=") + d + ": duration: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("a run has from 1 to 2^53 periods"), std::string::npos) << r.err;
  }
  // The largest accepted: exactly 2^53 periods (refused later only if it
  // cannot be built; here it is built, not run).
  auto r = test::run_cli({"check", s, "--set", "duration=9007199254740.992"});
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(Faults, NonFiniteTaskOutputStopsTheRunAtItsTick) {
  // The example: a gain of 1e308 makes the PID's force infinite.
  const auto dir = test::temp_dir("faults_nan_pid");
  auto r = test::run_cli({"run", test::source_path("scenarios/example_pid.yaml"), "--out", (dir / "pid").string(),
                          "--set", "tasks.controller.params.kp=[1e308,1e308,1e308]", "--set", "expect=[]",
                          "--no-plots"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("non-finite output at t = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("task controller (plugin pid) wrote wrench_cmd.f."), std::string::npos) << r.err;
  YAML::Node j = YAML::LoadFile((dir / "pid" / "summary.json").string());
  EXPECT_FALSE(j["ok"].as<bool>());
  // At a known tick: the test relay writes NaN from t = 0.2 s.
  const std::string s = test::write_file(dir / "s.yaml", relay_scenario());
  r = test::run_cli({"run", s, "--out", (dir / "relay").string(), "--set", "tasks.a.params.nan_at=0.2"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("non-finite output at t = 0.2 s: task a (plugin relay) wrote rate_cmd.value = nan"),
            std::string::npos) << r.err;
  j = YAML::LoadFile((dir / "relay" / "summary.json").string());
  EXPECT_FALSE(j["ok"].as<bool>());
  EXPECT_EQ(j["ticks"].as<int>(), 201);
  EXPECT_DOUBLE_EQ(j["sim_time_s"].as<double>(), 0.2);
  // The failing tick's row is in the log, with the NaN; nothing after it.
  const auto rows = test::lines(test::read_file(dir / "relay" / "log.csv"));
  ASSERT_EQ(rows.size(), 202u);
  EXPECT_EQ(rows.back().substr(0, rows.back().find(',')), "0.2");
  EXPECT_NE(rows.back().find("nan"), std::string::npos) << rows.back();
  EXPECT_EQ(j["log"]["rows"].as<int>(), 201);
}

TEST(Faults, NonFinitePlantOutputStopsTheRun) {
  const auto dir = test::temp_dir("faults_inf_plant");
  const std::string s = test::write_file(dir / "s.yaml", relay_scenario("", ", params: {inf_at: 0.3}"));
  const auto r = test::run_cli({"run", s, "--out", (dir / "out").string()});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("non-finite output at t = 0.3 s: plant (plugin integrator) wrote x.value = inf"),
            std::string::npos) << r.err;
  const YAML::Node j = YAML::LoadFile((dir / "out" / "summary.json").string());
  EXPECT_FALSE(j["ok"].as<bool>());
  EXPECT_EQ(j["ticks"].as<int>(), 301);
}

TEST(Faults, NonFiniteScenarioSignalValuesAreRefusedAtLoad) {
  const auto dir = test::temp_dir("faults_inf_signal");
  std::string text = relay_scenario("timeline:\n  - {at: 0.1, set: {v.value: .inf}}\n");
  const std::string s = test::write_file(dir / "s.yaml", text);
  const auto r = test::run_cli({"check", s});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(s + ":12:30: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("timeline[0].set.v.value: signal values must be finite, got inf"), std::string::npos) << r.err;
}

TEST(Faults, ComplexYamlKeysNameTheFileAndLine) {
  const auto dir = test::temp_dir("faults_complex_key");
  const std::string s = test::write_file(
      dir / "s.yaml", "name: k\nduration: 1\nplant: integrator\ntasks:\n  ? [a, b]\n  : relay\n");
  const auto r = test::run_cli({"check", s});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(s + ":5:5: tasks: a key must be a plain name, not a list"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("yaml-cpp"), std::string::npos) << r.err;
}

TEST(Faults, VehicleFileMessagesNameWhatChoseTheFile) {
  const auto dir = test::temp_dir("faults_vehicle");
  const std::string s = test::write_file(dir / "s.yaml", relay_scenario("vehicle: /dev/zero\n"));
  auto r = test::run_cli({"check", s});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cannot read vehicle file '/dev/zero': it is not a regular file"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(vehicle file chosen by " + s + ":11:10 vehicle)"), std::string::npos) << r.err;
  const std::string ok = test::write_file(dir / "ok.yaml", relay_scenario());
  r = test::run_cli({"check", ok, "--set", "vehicle=/dev/zero"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("(vehicle file chosen by --set vehicle=/dev/zero vehicle)"), std::string::npos) << r.err;
  // A bad value inside the vehicle file: its own line, and what chose it.
  test::write_file(dir / "v.yaml", "body:\n  mass: heavy\n");
  r = test::run_cli({"check", ok, "--set", "vehicle=" + (dir / "v.yaml").string(), "--set", "tasks.a.params={}"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find((dir / "v.yaml").string() + ":2:9: body.mass: expected a number, got 'heavy' (vehicle file chosen by --set vehicle="),
            std::string::npos) << r.err;
}

TEST(Faults, FifosDevicesFoldersAndHugeFilesAreRefusedWithoutBlocking) {
  const auto dir = test::temp_dir("faults_fifo");
  const fs::path fifo = dir / "s.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  auto r = test::run_cli_limited({"check", fifo.string()}, 0, 30);
  ASSERT_NE(r.code, -2) << "blocked on the FIFO";
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cannot read scenario '" + fifo.string() + "': it is not a regular file"), std::string::npos)
      << r.err;
  r = test::run_cli({"check", dir.string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("it is a folder"), std::string::npos) << r.err;
  std::string big = relay_scenario() + "description: \"";
  big.append(2 << 20, 'x');
  big += "\"\n";
  const std::string s = test::write_file(dir / "big.yaml", big);
  r = test::run_cli({"check", s});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("more than the 1048576 bytes a scenario may have"), std::string::npos) << r.err;
}

// Copies the test plugin "planted" into `folder` (mode `folder_mode`, the
// file `file_mode`), runs omniexec with only that folder on the search path,
// and says whether the plugin's library constructor ran.
bool planted_ran(const fs::path& folder, mode_t folder_mode, mode_t file_mode, const std::vector<std::string>& args,
                 test::CliResult& r) {
  fs::create_directories(folder);
  const fs::path so = folder / "omniexec_plugin_planted.so";
  fs::copy_file(fs::path(OMNIEXEC_BINARY_DIR) / "tests" / "plugins" / "omniexec_plugin_planted.so", so,
                fs::copy_options::overwrite_existing);
  ::chmod(so.c_str(), file_mode);
  ::chmod(folder.c_str(), folder_mode);
  const fs::path marker = folder.parent_path() / "constructor_ran";
  fs::remove(marker);
  ::setenv("OMNIEXEC_TEST_PLANTED_MARKER", marker.c_str(), 1);
  ::setenv("OMNIEXEC_PLUGIN_PATH", folder.c_str(), 1);
  r = test::run_cli(args, "planted");
  ::unsetenv("OMNIEXEC_TEST_PLANTED_MARKER");
  ::chmod(folder.c_str(), 0755);
  return fs::exists(marker);
}

TEST(Faults, PluginsOthersCouldHaveWrittenAreNeverOpened) {
  const auto dir = test::temp_dir("faults_planted");
  const std::string saved = std::getenv("OMNIEXEC_PLUGIN_PATH") ? std::getenv("OMNIEXEC_PLUGIN_PATH") : "";
  const std::string s = test::write_file(dir / "s.yaml",
                                         "name: p\nduration: 0.01\nplant: msd\nsignals: {wrench_cmd: {type: wrench}}\ntasks: {x: planted}\n");
  test::CliResult r;
  // The control: a folder only its owner can write: the library is opened
  // (its constructor runs), so the test can see a constructor run at all.
  EXPECT_TRUE(planted_ran(dir / "safe", 0755, 0644, {"plugins"}, r)) << r.out << r.err;
  EXPECT_NE(r.out.find("planted  (test, task plugin"), std::string::npos) << r.out;
  EXPECT_TRUE(planted_ran(dir / "safe", 0755, 0644, {"run", s, "--out", (dir / "out").string()}, r)) << r.err;
  EXPECT_EQ(r.code, 0) << r.err;
  // A world-writable folder, a group-writable folder (root's group is not
  // private), a world-writable file: refused before dlopen(), by `plugins`
  // and by `run`.
  for (const auto& [name, folder_mode, file_mode, why] :
       std::vector<std::tuple<std::string, mode_t, mode_t, std::string>>{
           {"world", 0777, 0644, "is writable by others (mode 0777)"},
           {"sticky", 01777, 0644, "is writable by others (mode 1777)"},
           {"file", 0755, 0666, "is writable by others (mode 0666)"}}) {
    EXPECT_FALSE(planted_ran(dir / name, folder_mode, file_mode, {"plugins"}, r)) << name;
    EXPECT_NE(r.out.find("refused plugin library " + (dir / name / "omniexec_plugin_planted.so").string()),
              std::string::npos) << name << "\n" << r.out;
    EXPECT_NE(r.out.find(why), std::string::npos) << name << "\n" << r.out;
    EXPECT_FALSE(planted_ran(dir / name, folder_mode, file_mode, {"run", s, "--out", (dir / "out").string()}, r))
        << name;
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(why), std::string::npos) << name << "\n" << r.err;
  }
  ::setenv("OMNIEXEC_PLUGIN_PATH", saved.c_str(), 1);
}

}  // namespace
}  // namespace omniexec
