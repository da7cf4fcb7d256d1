// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "recorder.hpp"

#include <fcntl.h>
#include <unistd.h>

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
bool write_all(int fd, const std::string& text) {
  std::size_t off = 0;
  while (off < text.size()) {
    ssize_t n = ::write(fd, text.data() + off, text.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    off += static_cast<std::size_t>(n);
  }
  return true;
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
  if (!write_all(fd_, header)) {
    throw std::runtime_error("cannot write log file '" + path + "': " + std::strerror(errno));
  }
  thread_ = std::thread([this] { run(); });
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
  if (!write_all(fd_, buffer)) {
    error_ = "writing log file '" + path_ + "' failed: " + std::strerror(errno);
    return false;
  }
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
    if (::fsync(fd_) != 0 && errno != EINVAL && error_.empty()) {
      error_ = "fsync of log file '" + path_ + "' failed: " + std::strerror(errno);
    }
    ::close(fd_);
    fd_ = -1;
  }
  return error_.empty();
}

}  // namespace omniexec
