// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "output.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace omniexec::cli {
namespace fs = std::filesystem;

bool write_file_atomic(const fs::path& path, const std::string& text, std::string& error) {
  const std::string tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    error = path.string() + ": " + std::strerror(errno);
    return false;
  }
  std::size_t off = 0;
  int err = 0;
  while (off < text.size()) {
    const ssize_t n = ::write(fd, text.data() + off, text.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      err = n < 0 ? errno : EFBIG;
      break;
    }
    off += static_cast<std::size_t>(n);
  }
  // fsync before the rename: after a crash the file is either the old one
  // or the whole new one.
  if (err == 0 && ::fsync(fd) != 0 && errno != EINVAL) err = errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err == 0 && ::rename(tmp.c_str(), path.c_str()) != 0) err = errno;
  if (err != 0) {
    ::unlink(tmp.c_str());  // no temporary file survives a failure
    error = path.string() + ": " + std::strerror(err);
    return false;
  }
  return true;
}

}  // namespace omniexec::cli
