// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Shared helpers for the cross-cutting tests: temporary files, running the
// real omniexec binary, reading files.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <thread>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace omniexec::test {

inline std::filesystem::path temp_dir(const std::string& name) {
  auto dir = std::filesystem::path(OMNIEXEC_BINARY_DIR) / "tests" / "tmp" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string write_file(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path.string();
}

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string omniexec_binary() { return std::string(OMNIEXEC_BINARY_DIR) + "/bin/omniexec"; }
inline std::string source_path(const std::string& rel) { return std::string(OMNIEXEC_SOURCE_DIR) + "/" + rel; }

struct CliResult {
  int code = -1;
  std::string out;
  std::string err;
};

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Run the real binary $B/bin/<binary> with `args`; capture stdout, stderr, exit code.
inline CliResult run_tool(const std::string& binary, const std::vector<std::string>& args,
                          const std::string& tag = "cli") {
  static int counter = 0;
  auto dir = std::filesystem::path(OMNIEXEC_BINARY_DIR) / "tests" / "tmp" / "cli_capture";
  std::filesystem::create_directories(dir);
  const std::string base = (dir / (tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++))).string();
  std::string cmd = shell_quote(std::string(OMNIEXEC_BINARY_DIR) + "/bin/" + binary);
  for (const auto& a : args) cmd += " " + shell_quote(a);
  cmd += " >" + shell_quote(base + ".out") + " 2>" + shell_quote(base + ".err") + " </dev/null";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_file(base + ".out");
  r.err = read_file(base + ".err");
  return r;
}

/// Run the real omniexec binary with `args`.
inline CliResult run_cli(const std::vector<std::string>& args, const std::string& tag = "cli") {
  return run_tool("omniexec", args, tag);
}
/// Run the vehicle tool omniexec-omniquad (envelope, servo-id) with `args`.
inline CliResult run_omniquad(const std::vector<std::string>& args, const std::string& tag = "omniquad") {
  return run_tool("omniexec-omniquad", args, tag);
}

/// Run the real omniexec binary without a shell, with an optional file size
/// limit (RLIMIT_FSIZE, bytes; 0 = none) and a time limit: a run still going
/// after `timeout_s` is killed and reported as code -2 (a hang).
inline CliResult run_cli_limited(const std::vector<std::string>& args, std::uint64_t fsize_limit,
                                 double timeout_s, const std::string& tag = "cli_limited") {
  static int counter = 0;
  auto dir = std::filesystem::path(OMNIEXEC_BINARY_DIR) / "tests" / "tmp" / "cli_capture";
  std::filesystem::create_directories(dir);
  const std::string base = (dir / (tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++))).string();
  const pid_t pid = fork();
  if (pid == 0) {
    const int out = ::open((base + ".out").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open((base + ".err").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    dup2(in, 0);
    dup2(out, 1);
    dup2(err, 2);
    if (fsize_limit > 0) {
      struct rlimit rl {static_cast<rlim_t>(fsize_limit), static_cast<rlim_t>(fsize_limit)};
      setrlimit(RLIMIT_FSIZE, &rl);
    }
    std::vector<std::string> all{"omniexec"};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(omniexec_binary().c_str(), argv.data());
    _exit(127);
  }
  CliResult r;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (true) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) {
      r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      break;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      r.code = -2;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  r.out = read_file(base + ".out");
  r.err = read_file(base + ".err");
  return r;
}

inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// Every line of a CSV has as many fields as the header and ends in '\n'.
/// log.csv as columns by header name (without the unit), rows keyed by tick
/// (t [s] times the base rate). at() throws std::out_of_range for an unknown
/// tick or column.
struct TickLog {
  std::map<std::string, std::size_t> col;
  std::map<std::int64_t, std::vector<double>> rows;
  double at(std::int64_t tick, const std::string& name) const { return rows.at(tick).at(col.at(name)); }
};
inline TickLog read_tick_log(const std::string& text, double rate_hz = 1000.0) {
  TickLog log;
  const auto ls = lines(text);
  if (ls.empty()) return log;
  std::stringstream hs(ls.at(0));
  std::string h;
  for (std::size_t i = 0; std::getline(hs, h, ','); ++i) log.col[h.substr(0, h.find(" ["))] = i;
  for (std::size_t r = 1; r < ls.size(); ++r) {
    std::vector<double> v;
    std::stringstream rs(ls[r]);
    std::string c;
    // strtod, not stod: the log holds subnormal values (stod throws on them).
    while (std::getline(rs, c, ',')) v.push_back(std::strtod(c.c_str(), nullptr));
    if (!v.empty()) log.rows[std::llround(v.at(0) * rate_hz)] = v;
  }
  return log;
}

inline std::size_t check_csv_complete(const std::string& text) {
  EXPECT_FALSE(text.empty());
  if (text.empty()) return 0;
  EXPECT_EQ(text.back(), '\n') << "last row incomplete";
  const auto rows = lines(text);
  const auto commas = std::count(rows[0].begin(), rows[0].end(), ',');
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(std::count(rows[i].begin(), rows[i].end(), ','), commas) << "row " << i;
  }
  return rows.size() - 1;
}

// Start omniexec on a long run, wait for rows, send `sig`, check the result.
inline void interrupt_run(int sig, const std::string& scenario_text,
                          const std::vector<std::string>& extra_args) {
  const auto dir = temp_dir("signal_" + std::to_string(sig) + "_" + std::to_string(extra_args.size()));
  const std::string s = write_file(dir / "s.yaml", scenario_text);
  const std::string out = (dir / "out").string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    std::vector<std::string> args{"omniexec", "run", s, "--out", out};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(omniexec_binary().c_str(), argv.data());
    _exit(127);
  }
  // Wait (bounded) until the log holds a good number of rows.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    std::error_code ec;
    if (std::filesystem::file_size(std::filesystem::path(out) / "log.csv", ec) > 5000 && !ec) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(kill(pid, sig), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
  const std::size_t rows = check_csv_complete(read_file(std::filesystem::path(out) / "log.csv"));
  EXPECT_GT(rows, 100u);
  const YAML::Node j = YAML::LoadFile(out + "/summary.json");
  EXPECT_FALSE(j["ok"].as<bool>());
  EXPECT_TRUE(j["interrupted"].as<bool>());
  EXPECT_EQ(j["signal"].as<int>(), sig);
  EXPECT_EQ(j["log"]["rows"].as<std::size_t>(), rows);
  // Every recorded row is one tick apart at 100 Hz: no row lost in between.
  const auto all = lines(read_file(std::filesystem::path(out) / "log.csv"));
  EXPECT_NEAR(std::stod(all.back().substr(0, all.back().find(','))), 0.01 * static_cast<double>(rows - 1), 1e-9);
}

// A PNG file's structure (PNG spec, ISO/IEC 15948): the signature, then
// chunks of [length, type, data, CRC-32 of type and data], the first IHDR
// (13 bytes: width, height, ...), at least one IDAT, the last IEND. Returns
// "" when `data` is such a file of width x height pixels, else what is wrong.
inline std::string png_problem(const std::string& data, std::uint32_t width, std::uint32_t height) {
  static const std::string kSignature("\x89PNG\r\n\x1a\n", 8);
  if (data.size() < 8 || data.compare(0, 8, kSignature) != 0) return "no PNG signature";
  auto u32 = [&](std::size_t at) {
    return (std::uint32_t(std::uint8_t(data[at])) << 24) | (std::uint32_t(std::uint8_t(data[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(data[at + 2])) << 8) | std::uint32_t(std::uint8_t(data[at + 3]));
  };
  auto crc32 = [&](std::size_t at, std::size_t n) {  // reflected, polynomial 0xEDB88320
    std::uint32_t c = 0xFFFFFFFFu;
    for (std::size_t i = at; i < at + n; ++i) {
      c ^= std::uint8_t(data[i]);
      for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return c ^ 0xFFFFFFFFu;
  };
  std::size_t at = 8, idat = 0;
  std::string first, last;
  while (at + 12 <= data.size()) {
    const std::uint32_t n = u32(at);
    if (at + 12 + n > data.size()) return "chunk at byte " + std::to_string(at) + " runs past the end";
    const std::string type = data.substr(at + 4, 4);
    if (crc32(at + 4, 4 + n) != u32(at + 8 + n)) return "bad CRC in chunk " + type;
    if (first.empty()) {
      first = type;
      if (type != "IHDR" || n != 13) return "the first chunk is not a 13-byte IHDR";
      if (u32(at + 8) != width || u32(at + 12) != height) {
        return "size " + std::to_string(u32(at + 8)) + "x" + std::to_string(u32(at + 12)) + ", expected " +
               std::to_string(width) + "x" + std::to_string(height);
      }
    }
    if (type == "IDAT") ++idat;
    last = type;
    at += 12 + n;
  }
  if (at != data.size()) return "trailing bytes after the last chunk";
  if (idat == 0) return "no IDAT chunk";
  if (last != "IEND") return "the last chunk is not IEND";
  return "";
}

// summary.json without the lines that depend on the wall clock.
inline std::string deterministic_part(const std::string& summary) {
  std::string out;
  for (const auto& l : lines(summary)) {
    if (l.find("_ns\"") != std::string::npos || l.find("wall_time_s") != std::string::npos ||
        l.find("realtime_factor") != std::string::npos || l.find("\"file\"") != std::string::npos) {
      continue;
    }
    out += l + "\n";
  }
  return out;
}

// One run of a scenario (a path relative to the checkout) through the real
// binary with --no-plots and `extra` arguments, into tests/tmp/<tag>: the
// result, the output folder, events.csv's lines and summary.json.
struct ScenarioRun {
  CliResult r;
  std::filesystem::path out;
  std::vector<std::string> events;
  YAML::Node summary;
};
inline ScenarioRun run_scenario(const std::string& scenario, const std::string& tag,
                                const std::vector<std::string>& extra = {}) {
  ScenarioRun x;
  x.out = temp_dir(tag);
  std::vector<std::string> args{"run", source_path(scenario), "--out", x.out.string(), "--no-plots"};
  args.insert(args.end(), extra.begin(), extra.end());
  x.r = run_cli(args, tag);
  x.events = lines(read_file(x.out / "events.csv"));
  x.summary = YAML::LoadFile((x.out / "summary.json").string());
  return x;
}

// Run `scenario` twice through the real binary (with `extra` arguments) and
// expect byte-identical log.csv files and equal summaries apart from the
// wall-clock lines. `tag` names the output folder under tests/tmp: give each
// caller its own, since test programs may run in parallel.
inline void expect_deterministic(const std::string& scenario,
                                 const std::vector<std::string>& extra = {},
                                 const std::string& tag = "determinism") {
  const auto dir = temp_dir(tag);
  std::string logs[2], summaries[2];
  for (int i = 0; i < 2; ++i) {
    std::vector<std::string> args{"run", scenario, "--quiet", "--out", (dir / std::to_string(i)).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    auto r = run_cli(args, tag);
    ASSERT_LE(r.code, 1) << r.err;
    logs[i] = read_file(dir / std::to_string(i) / "log.csv");
    summaries[i] = read_file(dir / std::to_string(i) / "summary.json");
  }
  ASSERT_GT(logs[0].size(), 1000u);
  EXPECT_TRUE(logs[0] == logs[1]) << "log.csv differs between two runs of " << scenario;
  EXPECT_EQ(deterministic_part(summaries[0]), deterministic_part(summaries[1]));
}

}  // namespace omniexec::test
