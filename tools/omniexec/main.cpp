// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// omniexec: the command-line front end. See `omniexec --help`.
#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "sweep_command.hpp"

int main(int argc, char** argv) {
  using namespace omniexec::cli;
  CLI::App app{"omniexec: a deterministic real-time control executive.\n"
               "Runs a control stack of plugins against a plant plugin, as a scenario file says."};
  app.set_version_flag("--version", OMNIEXEC_VERSION_STRING);
  app.require_subcommand(1);

  RunArgs run_args;
  auto* run_cmd = app.add_subcommand(
      "run", "Run a scenario (in simulated time unless its clock says otherwise, or --clock);\n"
             "write OUT/log.csv and OUT/summary.json.\n"
             "Exit code: 0 all expectations met, 1 an expectation failed or the run failed,\n"
             "2 bad input, 128+N when stopped by signal N (log and summary still written).");
  run_cmd->add_option("scenario", run_args.scenario, "Scenario YAML file")->required();
  run_cmd->add_option("-o,--out", run_args.out, "Output folder (default out/<scenario name>)");
  run_cmd->add_option("-s,--set", run_args.sets,
                      "Override a scenario value: key.path=value (YAML), e.g. "
                      "plant.params.mass=2 or tasks.controller.rate=500; repeatable")
      ->allow_extra_args(false);
  run_cmd->add_flag("-q,--quiet", run_args.quiet, "Print only the one-line result");
  run_cmd->add_flag("--no-log", run_args.no_log, "Do not write log.csv");
  run_cmd->add_flag("--no-plots", run_args.no_plots, "Do not draw OUT/plots/*.png (report.html without images)");
  run_cmd->add_option("--clock", run_args.clock,
                      "Clock: sim (virtual time), realtime (paced, SCHED_FIFO, mlockall) or "
                      "scaled (paced, realtime.scale times faster); same as --set clock=...")
      ->check(CLI::IsMember({"sim", "realtime", "scaled"}));

  std::string check_file;
  std::vector<std::string> check_sets;
  auto* check_cmd = app.add_subcommand(
      "check", "Validate a scenario without running it: loads and configures every plugin,\n"
               "checks parameters, rates and wiring, prints the execution order.\n"
               "Exit code 0 when valid, 2 otherwise.");
  check_cmd->add_option("scenario", check_file, "Scenario YAML file")->required();
  check_cmd->add_option("-s,--set", check_sets, "Override a scenario value (as for run)")
      ->allow_extra_args(false);

  std::string plugin_name;
  bool show_path = false;
  auto* plugins_cmd = app.add_subcommand(
      "plugins", "List every plugin on the search path ($OMNIEXEC_PLUGIN_PATH, then the\n"
                 "folder next to libomniexec, then the install prefix) with its parameters\n"
                 "and ports.");
  plugins_cmd->add_option("name", plugin_name, "Show only this plugin");
  plugins_cmd->add_flag("--path", show_path, "Print the search path");

  TimingArgs timing_args;
  timing_args.scenario = OMNIEXEC_DEFAULT_TIMING_SCENARIO;
  auto* timing_cmd = app.add_subcommand(
      "timing", "Real-time timing report: runs a bare periodic loop (the machine's own limit,\n"
                "like cyclictest) and then the scenario's full stack, at the same rate,\n"
                "SCHED_FIFO priority and pinning, and prints both wake-up latency histograms\n"
                "side by side with their ratios. Writes OUT/timing.json and OUT/summary.json.");
  timing_cmd->add_option("--scenario", timing_args.scenario, "Scenario whose stack to run")
      ->capture_default_str();
  timing_cmd->add_option("--rate", timing_args.rate_hz, "Base rate [Hz] (default: the scenario's)");
  timing_cmd->add_option("--duration", timing_args.duration_s, "Seconds for each of the two runs")
      ->capture_default_str();
  timing_cmd->add_option("--priority", timing_args.priority, "SCHED_FIFO priority (default: the scenario's)");
  timing_cmd->add_option("--cpu", timing_args.cpu, "Pin to this CPU (-1: no pinning; default: the scenario's)");
  timing_cmd->add_flag("--cyclictest", timing_args.cyclictest,
                       "Also run rt-tests' cyclictest with the same settings, if installed");
  timing_cmd->add_option("-o,--out", timing_args.out, "Output folder (default out/timing)");

  SweepArgs sweep_args;  // omniexec sweep (sweep_command.cpp, docs/sweeps.md)
  auto* sweep_cmd = app.add_subcommand("sweep", "Run scenarios over a grid or list of --set variations in parallel\n"
      "processes; write OUT/results.csv and .md (one row per run). Exit 0 all ok, 1 a run not ok, 2 bad file.");
  sweep_cmd->add_option("sweep", sweep_args.file, "Sweep YAML file")->required();
  sweep_cmd->add_option("-o,--out", sweep_args.out, "Output folder (default out/<sweep name>)");
  sweep_cmd->add_option("-j,--jobs", sweep_args.jobs, "Parallel runs (default: the file's, else the core count)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  if (*run_cmd) return run(run_args);
  if (*check_cmd) return check(check_file, check_sets);
  if (*plugins_cmd) return plugins(plugin_name, show_path);
  if (*timing_cmd) return timing(timing_args);
  if (*sweep_cmd) return sweep(sweep_args);
  return kExitBadInput;
}
