// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// omniexec-omniquad: the tools of the omnidirectional tilt-rotor quadrotor
// (the vehicle of plugins/common/omniquad), kept out of the generic omniexec
// command, which links no vehicle code. See `omniexec-omniquad --help`.
#include <CLI/CLI.hpp>

#include "envelope_command.hpp"
#include "output.hpp"
#include "servo_id_command.hpp"

int main(int argc, char** argv) {
  using namespace omniexec::cli;
  CLI::App app{"omniexec-omniquad: tools for the omnidirectional tilt-rotor quadrotor (OmniQuad):\n"
               "its wrench envelope through an allocator plugin, and the servo model fitted to a log."};
  app.set_version_flag("--version", OMNIEXEC_VERSION_STRING);
  app.require_subcommand(1);

  ServoIdArgs servo_id_args;
  auto* servo_id_cmd = app.add_subcommand(
      "servo-id", "Fit the servo model (dead time -> rate limit -> first-order lag) to a\n"
                  "command/angle log (omniexec run's log.csv, or a bench log in the same columns)\n"
                  "and print a servo: block for the vehicle file. Exit code 0, or 2 when the log\n"
                  "is refused. See docs/servo_lag.md.");
  servo_id_cmd->add_option("log", servo_id_args.log, "Log CSV file")->required();
  servo_id_cmd->add_option("--servo", servo_id_args.servo, "Servo index, or 'all'")->capture_default_str();
  servo_id_cmd->add_option("--time-column", servo_id_args.time_column, "Time column [s]")->capture_default_str();
  servo_id_cmd->add_option("--command-prefix", servo_id_args.command_prefix,
                           "Command columns <prefix>.<i> [rad]")->capture_default_str();
  servo_id_cmd->add_option("--angle-prefix", servo_id_args.angle_prefix,
                           "Angle columns <prefix>.<i> [rad]")->capture_default_str();
  servo_id_cmd->add_option("--max-dead-time", servo_id_args.max_dead_time,
                           "Largest dead time searched [s]")->capture_default_str();

  EnvelopeArgs env_args;  // envelope (envelope_command.cpp, docs/envelope.md)
  auto* env_cmd = app.add_subcommand("envelope", "Wrench envelope of the vehicle through its allocator plugin: axis maxima,\n"
      "efficiency indices, 3D plots; writes OUT/envelope.md and OUT/envelope.json. Exit 0, or 2 on bad input.");
  env_cmd->add_option("vehicle", env_args.vehicle, "Vehicle YAML file")->required();
  env_cmd->add_option("--allocator", env_args.allocator, "Allocator plugin")->capture_default_str();
  env_cmd->add_option("--params", env_args.params, "Allocator parameters, a YAML map")->capture_default_str();
  env_cmd->add_option("--compare", env_args.compare,
                      "A second allocator plugin, side by side with the first (e.g. omni_prio)");
  env_cmd->add_option("--compare-params", env_args.compare_params, "Its parameters, a YAML map")
      ->capture_default_str();
  env_cmd->add_option("--samples", env_args.samples, "Random wrenches per set")->capture_default_str();
  env_cmd->add_option("--seed", env_args.seed, "Random seed")->capture_default_str();
  env_cmd->add_option("-o,--out", env_args.out, "Output folder (default out/envelope)");
  env_cmd->add_flag("--no-plots", env_args.no_plots, "Skip the gnuplot PNGs");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  if (*servo_id_cmd) return servo_id(servo_id_args);
  if (*env_cmd) return envelope(env_args);
  return kExitBadInput;
}
