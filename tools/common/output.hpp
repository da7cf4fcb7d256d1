// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// What every omniexec command-line tool shares: the exit codes and writing
// an output file so that a reader never sees half of it. Non-real-time.
#pragma once

#include <filesystem>
#include <string>

namespace omniexec::cli {

// Exit codes of every command (omniexec, omniexec-omniquad).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;    // an expectation failed, the run failed, an output could not be written
inline constexpr int kExitBadInput = 2;  // bad scenario, plugin, parameter, file or command line

/// Write `text` to `path` through a temporary file (written, fsync'ed and
/// renamed), so a reader never sees half a file; the temporary file is
/// removed when that fails. False with `error` = "<path>: <system error>".
bool write_file_atomic(const std::filesystem::path& path, const std::string& text, std::string& error);

}  // namespace omniexec::cli
