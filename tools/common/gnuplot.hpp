// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Drawing with gnuplot, safely: scenario text never reaches gnuplot as
// anything but the inside of a single-quoted string, and gnuplot runs
// without a shell. Non-real-time.
//
// In a gnuplot single-quoted string nothing is special (no backslash
// escapes, no backquote command substitution, no @macro expansion) except
// the quote itself, which is doubled; a line break would end the string and
// start a new command (`!cmd`, `system(...)`), so quote() never lets one
// through (the scenario loader refuses control characters already).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace omniexec::cli {

/// `text` as a gnuplot single-quoted string: quotes doubled, every control
/// character (below 0x20, and 0x7f) replaced by a space.
std::string gnuplot_quote(std::string_view text);

/// True when a `gnuplot` executable is on PATH.
bool gnuplot_found();

/// Run gnuplot on `script` with `dir` as its working folder (so the script
/// names its files relative to `dir`, and no path needs quoting), without a
/// shell: fork, chdir, exec. The script is written to `script_file` and
/// gnuplot's messages to `script_file` with the extension ".err" (both may
/// lie outside `dir`). False with `error` set (naming the .err file) when
/// the script cannot be written, gnuplot is missing, or it fails.
bool run_gnuplot(const std::filesystem::path& dir, const std::filesystem::path& script_file,
                 const std::string& script, std::string& error);

/// True when `png` exists and ends with a PNG's IEND chunk, i.e. gnuplot
/// wrote all of it (a full disk leaves a short file and gnuplot may still
/// exit 0). Else false with `error` naming the file.
bool png_complete(const std::filesystem::path& png, std::string& error);

}  // namespace omniexec::cli
