// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Behaviour does not change by accident: every shipped scenario (and the
// Simbody plant on two of them) is run through the real binary, and the
// SHA-256 of its log.csv, of its tables and of summary.json without the
// wall-clock lines must equal tests/golden/shipped.sha256. A deliberate
// change of behaviour regenerates that file (`tools/golden --update`, which
// prints the runs whose outputs changed) in the same commit, and says so.
#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

#include "support.hpp"

namespace omniexec {
namespace {

namespace fs = std::filesystem;

std::string sha256_of(const std::string& text) {
  const auto dir = fs::path(OMNIEXEC_BINARY_DIR) / "tests" / "tmp" / "golden_hash";
  fs::create_directories(dir);
  const fs::path file = dir / ("in_" + std::to_string(::getpid()));
  test::write_file(file, text);
  FILE* p = ::popen(("sha256sum " + test::shell_quote(file.string())).c_str(), "r");
  char buf[128] = {};
  const bool got = p != nullptr && std::fgets(buf, sizeof buf, p) != nullptr;
  if (p != nullptr) ::pclose(p);
  const std::string line = got ? buf : "";
  return line.substr(0, line.find(' '));
}

struct GoldenRun {
  std::string name;  // as in shipped.sha256
  std::string scenario;
  std::vector<std::string> args;
};

const std::vector<GoldenRun>& golden_runs() {
  static const std::vector<GoldenRun> runs = {
      {"example_pid", "scenarios/example_pid.yaml", {}},
      {"hover_step", "scenarios/hover_step.yaml", {}},
      {"hover_tilted", "scenarios/hover_tilted.yaml", {}},
      {"wall_push", "scenarios/wall_push.yaml", {}},
      {"single_axis", "scenarios/single_axis.yaml", {}},
      {"takeoff_land", "scenarios/takeoff_land.yaml", {}},
      {"failsafe_link_loss", "scenarios/failsafe_link_loss.yaml", {}},
      {"failsafe_contact", "scenarios/failsafe_contact.yaml", {}},
      {"hover_step_simbody", "scenarios/hover_step.yaml", {"--set", "plant.plugin=simbody", "--set", "duration=6"}},
      {"wall_push_simbody", "scenarios/wall_push.yaml", {"--set", "plant.plugin=simbody", "--set", "duration=8"}},
  };
  return runs;
}

// "name file sha256" lines, sorted.
std::map<std::string, std::string> read_golden() {
  std::map<std::string, std::string> out;
  for (const auto& l : test::lines(test::read_file(test::source_path("tests/golden/shipped.sha256")))) {
    if (l.empty() || l[0] == '#') continue;
    std::istringstream in(l);
    std::string name, file, hash;
    in >> name >> file >> hash;
    out[name + " " + file] = hash;
  }
  return out;
}

// The shipped scenarios that need a device or another process (a serial
// joystick, a DDS joystick) and so have no golden run.
const std::set<std::string> kNotGolden = {"joystick_device", "remote_joystick"};

TEST(Golden, EveryShippedScenarioHasAGoldenRun) {
  for (const auto& e : fs::directory_iterator(test::source_path("scenarios"))) {
    if (e.path().extension() != ".yaml") continue;
    const std::string name = e.path().stem().string();
    if (kNotGolden.count(name)) continue;
    const bool listed = std::any_of(golden_runs().begin(), golden_runs().end(), [&](const GoldenRun& r) {
      return r.scenario == "scenarios/" + name + ".yaml";
    });
    EXPECT_TRUE(listed) << "scenarios/" << name << ".yaml has no golden run (golden_runs() in tests/golden_test.cpp)";
  }
}

TEST(Golden, ShippedScenariosGiveTheRecordedOutputsByteForByte) {
  const bool simbody = test::run_cli({"plugins", "simbody"}, "golden").code == 0;
  const auto golden = read_golden();
  const auto dir = test::temp_dir("golden");
  std::string measured;  // the file's text for these runs, for `tools/golden --update`
  for (const auto& run : golden_runs()) {
    if (!simbody && run.name.find("simbody") != std::string::npos) continue;
    const fs::path out = dir / run.name;
    std::vector<std::string> args{"run", test::source_path(run.scenario), "--out", out.string(), "--quiet",
                                  "--no-plots"};
    args.insert(args.end(), run.args.begin(), run.args.end());
    const auto r = test::run_cli(args, "golden");
    ASSERT_LE(r.code, 1) << run.name << "\n" << r.err;
    // The summary names the scenario by its path: hash it relative to the
    // checkout, so the hashes do not depend on where the checkout is.
    std::string summary = test::deterministic_part(test::read_file(out / "summary.json"));
    const std::string root = std::string(OMNIEXEC_SOURCE_DIR) + "/";
    for (auto pos = summary.find(root); pos != std::string::npos; pos = summary.find(root)) summary.erase(pos, root.size());
    std::vector<std::pair<std::string, std::string>> files{{"log.csv", test::read_file(out / "log.csv")},
                                                           {"summary.json", summary}};
    for (const auto& e : fs::directory_iterator(out)) {
      const std::string f = e.path().filename().string();
      if (f != "log.csv" && (e.path().extension() == ".csv" || e.path().extension() == ".md")) {
        files.emplace_back(f, test::read_file(e.path()));
      }
    }
    std::sort(files.begin(), files.end());
    for (const auto& [file, text] : files) {
      const std::string hash = sha256_of(text);
      measured += run.name + " " + file + " " + hash + "\n";
      const auto it = golden.find(run.name + " " + file);
      if (golden.empty()) continue;  // reported below, after the measured file is written
      if (it == golden.end()) {
        ADD_FAILURE() << run.name << " " << file << ": not in tests/golden/shipped.sha256";
        continue;
      }
      EXPECT_EQ(hash, it->second) << run.name << " " << file << " changed (" << run.scenario
                                  << "); if that is meant, run tools/golden --update and say why in the commit";
    }
  }
  test::write_file(dir / "shipped.sha256.measured", measured);
  EXPECT_FALSE(golden.empty()) << "tests/golden/shipped.sha256 holds no hash: run tools/golden --update";
}

}  // namespace
}  // namespace omniexec
