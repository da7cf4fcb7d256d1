// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// `omniexec-omniquad servo-id`: fit the servo model to a command/angle log and print a
// `servo:` block for the vehicle file (tools/servo_id/servo_id.hpp).
#pragma once

#include <string>

namespace omniexec::cli {

struct ServoIdArgs {
  std::string log;                                      // LOG.csv
  std::string servo = "0";                              // an index or "all"
  std::string time_column = "t [s]";
  std::string command_prefix = "actuator_cmd.alpha";
  std::string angle_prefix = "actuator_state.alpha";
  double max_dead_time = 0.1;                           // s
};

/// Exit code 0 (fitted, block printed on stdout) or 2 (refused: the reason
/// on stderr, naming the file and line).
int servo_id(const ServoIdArgs& args);

}  // namespace omniexec::cli
