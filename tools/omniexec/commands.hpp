// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The omniexec subcommands, kept apart from the CLI11 parsing in main.cpp
// (CLI11 is header-only and expensive to compile).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "output.hpp"  // exit codes, write_file_atomic

namespace omniexec::cli {

struct RunArgs {
  std::string scenario;
  std::string out;  // "" = out/<scenario name>
  std::vector<std::string> sets;
  bool quiet = false;
  bool no_log = false;
  bool no_plots = false;  // skip the PNGs (and report.html's images)
  std::string clock;  // "" = as the scenario says
};

int run(const RunArgs& args);

}  // namespace omniexec::cli
namespace omniexec {
struct Scenario;
struct RunSummary;
class Executive;
class PluginLoader;
}  // namespace omniexec
namespace omniexec::cli {

/// The scenario's tables as OUT/<name>.csv and .md, from the run's metrics.
bool write_tables(const Scenario& s, const RunSummary& r, const std::filesystem::path& out,
                  std::string& error);
/// The scenario's plots as OUT/plots/<name>.png (gnuplot on OUT/log.csv).
bool write_plots(const Scenario& s, const std::vector<std::string>& columns,
                 const std::filesystem::path& out, std::string& error);

/// Load `file` with `sets` and build its executive, printing the loader's
/// warnings (and refused swaps) on stderr; on bad input print the reason and
/// return nullptr (the caller exits with kExitBadInput). Used by run, check
/// and timing.
std::unique_ptr<Executive> build_run(const std::string& file, const std::vector<std::string>& sets,
                                     PluginLoader& loader);
/// Create the output folder `out` (and its parents); false, with the reason
/// printed, when it cannot.
bool make_output_folder(const std::filesystem::path& out);
int check(const std::string& scenario, const std::vector<std::string>& sets);
int plugins(const std::string& name, bool show_path);

struct TimingArgs {
  std::string scenario;  // the full stack to run
  double rate_hz = 0;    // 0 = the scenario's
  double duration_s = 10;
  int priority = 0;      // 0 = the scenario's (default 80)
  int cpu = -2;          // -2 = the scenario's
  bool cyclictest = false;
  std::string out;       // "" = out/timing
};

/// Realtime timing report: the bare periodic loop (the machine's own limit)
/// and the scenario's full stack, same rate, priority and pinning, one after
/// the other in this process; optionally cyclictest too.
int timing(const TimingArgs& args);

}  // namespace omniexec::cli
