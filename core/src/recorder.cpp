// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "recorder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace omniexec {

RowRing::RowRing(std::size_t width, std::size_t capacity_rows)
    : width_(width), capacity_(capacity_rows), data_(width * capacity_rows) {}

std::size_t RowRing::size() const noexcept {
  return static_cast<std::size_t>(head_.load(std::memory_order_acquire) -
                                  tail_.load(std::memory_order_acquire));
}

double* RowRing::begin_push() noexcept {
  const std::uint64_t head = head_.load(std::memory_order_relaxed);
  // tail_ only grows, so a stale copy can only make the ring look fuller than
  // it is: read the consumer's cache line only when the copy says full.
  if (head - tail_seen_ >= capacity_) {
    tail_seen_ = tail_.load(std::memory_order_acquire);
    if (head - tail_seen_ >= capacity_) return nullptr;
  }
  return data_.data() + (head % capacity_) * width_;
}

void RowRing::commit_push() noexcept {
  head_.store(head_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
}

bool RowRing::push(const double* row) noexcept {
  double* slot = begin_push();
  if (slot == nullptr) return false;
  std::memcpy(slot, row, width_ * sizeof(double));
  commit_push();
  return true;
}

bool RowRing::pop(double* row) noexcept {
  const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
  if (tail == head_.load(std::memory_order_acquire)) return false;
  std::memcpy(row, data_.data() + (tail % capacity_) * width_, width_ * sizeof(double));
  tail_.store(tail + 1, std::memory_order_release);
  return true;
}

namespace {
/// Write all of `text`, repeating on partial writes and EINTR. Returns the
/// bytes written: text.size(), or fewer with errno set (a write that wrote
/// nothing without an error, e.g. at a file size limit, is ENOSPC's twin:
/// reported as EFBIG).
std::size_t write_all(int fd, const std::string& text) {
  std::size_t off = 0;
  while (off < text.size()) {
    ssize_t n = ::write(fd, text.data() + off, text.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      return off;
    }
    if (n == 0) {
      errno = EFBIG;
      return off;
    }
    off += static_cast<std::size_t>(n);
  }
  return off;
}
}  // namespace

Recorder::Recorder(const std::string& path, std::vector<std::string> columns,
                   std::size_t capacity_rows)
    : path_(path), columns_(std::move(columns)), ring_(columns_.size(), capacity_rows) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error("cannot write log file '" + path + "': " + std::strerror(errno));
  }
  std::string header;
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (i) header += ',';
    header += columns_[i];
  }
  header += '\n';
  if (write_all(fd_, header) != header.size()) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    ::unlink(path.c_str());  // no log without its header
    throw std::runtime_error(path + ": " + std::strerror(err) + " (writing the log's header)");
  }
  bytes_whole_ = header.size();
  thread_ = std::thread([this] { run(); });
}

void Recorder::fail(const std::string& what, int err) {
  error_ = path_ + ": " + std::strerror(err) + " (" + what + "; the log holds " +
           std::to_string(rows_written_.load()) + " whole rows)";
  failed_.store(true, std::memory_order_release);
}

Recorder::~Recorder() { close(); }

bool Recorder::drain(std::string& buffer) {
  std::vector<double> row(ring_.width());
  buffer.clear();
  std::uint64_t n = 0;
  char num[32];
  while (ring_.pop(row.data())) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i) buffer += ',';
      const double v = row[i];
      if (std::isnan(v)) {
        buffer += "nan";
      } else {
        auto [p, ec] = std::to_chars(num, num + sizeof num, v);
        buffer.append(num, p);
      }
    }
    buffer += '\n';
    ++n;
    if (buffer.size() > (1u << 20)) break;  // keep chunks bounded
  }
  if (buffer.empty()) return true;
  const std::size_t written = write_all(fd_, buffer);
  if (written != buffer.size()) {
    const int err = errno;
    // Keep the whole rows of what was written and cut the partial one, so
    // the file holds whole rows only and rows_written() counts them.
    const std::size_t last_newline = buffer.rfind('\n', written == 0 ? 0 : written - 1);
    const std::size_t keep = (written == 0 || last_newline == std::string::npos) ? 0 : last_newline + 1;
    rows_written_.fetch_add(static_cast<std::uint64_t>(std::count(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(keep), '\n')));
    bytes_whole_ += keep;
    if (::ftruncate(fd_, static_cast<off_t>(bytes_whole_)) != 0) {
      const int terr = errno;
      fail("writing the log, and cutting its partial last row failed too: " + std::string(std::strerror(terr)), err);
      return false;
    }
    fail("writing the log", err);
    return false;
  }
  bytes_whole_ += written;
  rows_written_.fetch_add(n);
  return true;
}

void Recorder::run() {
  std::string buffer;
  buffer.reserve(1 << 21);
  while (!stop_.load(std::memory_order_acquire)) {
    if (ring_.size() == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    if (!drain(buffer)) return;
  }
  while (ring_.size() > 0) {
    if (!drain(buffer)) return;
  }
}

bool Recorder::close() {
  if (closed_) return error_.empty();
  closed_ = true;
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  if (fd_ >= 0) {
    if (::fsync(fd_) != 0 && errno != EINVAL && error_.empty()) fail("fsync of the log", errno);
    if (::close(fd_) != 0 && error_.empty()) fail("closing the log", errno);
    fd_ = -1;
  }
  return error_.empty();
}

}  // namespace omniexec
