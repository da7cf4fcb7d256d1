// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "gnuplot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "output.hpp"

extern char** environ;

namespace omniexec::cli {
namespace fs = std::filesystem;

std::string gnuplot_quote(std::string_view text) {
  std::string out = "'";
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\'') {
      out += "''";
    } else if (u < 0x20 || u == 0x7f) {
      out += ' ';
    } else {
      out += c;
    }
  }
  return out + "'";
}

bool gnuplot_found() {
  const char* path = std::getenv("PATH");
  std::string_view rest = path != nullptr ? path : "/usr/bin:/bin";
  while (true) {
    const auto colon = rest.find(':');
    const std::string dir(rest.substr(0, colon));
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0) return true;
    if (colon == std::string_view::npos) return false;
    rest.remove_prefix(colon + 1);
  }
}

bool run_gnuplot(const fs::path& dir, const fs::path& script_file, const std::string& script,
                 std::string& error) {
  if (!gnuplot_found()) {
    error = "gnuplot not found on PATH (apt-get install gnuplot-nox): no plots";
    return false;
  }
  std::error_code ec;
  const fs::path script_abs = fs::absolute(script_file, ec);
  fs::path err_file = script_abs;
  err_file.replace_extension(".err");
  if (!write_file_atomic(script_abs, script, error)) return false;

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const std::string script_arg = script_abs.string();
  char arg0[] = "gnuplot";
  char* argv[] = {arg0, const_cast<char*>(script_arg.c_str()), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    error = "cannot start gnuplot: " + std::string(std::strerror(rc));
    return false;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      error = "waiting for gnuplot: " + std::string(std::strerror(errno));
      return false;
    }
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    error = "gnuplot failed (" +
            (WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                               : "signal " + std::to_string(WTERMSIG(status))) +
            "): see " + err_file.string();
    return false;
  }
  return true;
}

bool png_complete(const fs::path& png, std::string& error) {
  // The last 12 bytes of every PNG: IEND chunk, length 0, type "IEND", CRC.
  static constexpr unsigned char kIend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  const int fd = ::open(png.c_str(), O_RDONLY | O_CLOEXEC);
  unsigned char tail[12] = {};
  bool ok = false;
  if (fd >= 0) {
    const off_t size = ::lseek(fd, 0, SEEK_END);
    ok = size >= 12 && ::pread(fd, tail, sizeof tail, size - 12) == 12 && std::memcmp(tail, kIend, 12) == 0;
    ::close(fd);
  }
  if (!ok) error = "plot " + png.string() + " was not written completely (disk full?)";
  return ok;
}

}  // namespace omniexec::cli
