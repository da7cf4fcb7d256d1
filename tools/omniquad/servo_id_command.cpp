// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "servo_id_command.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <exception>
#include <vector>

#include "output.hpp"
#include "servo_id.hpp"

namespace omniexec::cli {

int servo_id(const ServoIdArgs& args) {
  namespace sid = omniexec::servo_id;
  int servo = -1;
  if (args.servo != "all") {
    const char* end = args.servo.data() + args.servo.size();
    const auto [p, ec] = std::from_chars(args.servo.data(), end, servo);
    if (ec != std::errc() || p != end || servo < 0) {
      std::fprintf(stderr, "omniexec-omniquad: servo-id: --servo '%s' is not a servo index (0, 1, ...) or 'all'\n",
                   args.servo.c_str());
      return kExitBadInput;
    }
  }
  try {
    const sid::ServoLog log = sid::read_log(
        args.log, {args.time_column, args.command_prefix, args.angle_prefix}, servo);
    sid::FitOptions options;
    options.max_dead_time = args.max_dead_time;
    std::vector<sid::ServoFit> fits;
    std::vector<std::string> notes;
    std::string first_refusal;
    for (const sid::ServoTrace& trace : log.servos) {
      // --servo all: servos whose command never moves (unused slots) are
      // skipped; fit_servo refuses them with the reason.
      const auto [lo, hi] = std::minmax_element(trace.command.begin(), trace.command.end());
      if (servo < 0 && !(*hi > *lo)) {
        if (first_refusal.empty()) {
          try {
            sid::fit_servo(log, trace, options);
          } catch (const sid::LogError& e) {
            first_refusal = e.what();
          }
        }
        notes.push_back("servo " + std::to_string(trace.servo) + " skipped: its command '" +
                        trace.command_column + "' never moves");
        continue;
      }
      fits.push_back(sid::fit_servo(log, trace, options));
    }
    if (fits.empty()) throw sid::LogError(first_refusal + " (and so does every other servo's)");
    std::printf("%s", sid::format_fits(log, fits, notes).c_str());
    return kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "omniexec-omniquad: servo-id: %s\n", e.what());
    return kExitBadInput;
  }
}

}  // namespace omniexec::cli
