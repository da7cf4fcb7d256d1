// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The recorder: the tick pushes fixed-width rows of doubles into a
// preallocated single-producer single-consumer ring; a writer thread formats
// them as CSV and writes whole rows with write(2), so the file on disk only
// ever holds complete rows, whatever stops the run. When a write fails (a
// full disk, a file size limit, an I/O error) the file is cut back to its
// last whole row, rows_written() is the number of rows it holds, and the
// writer stops: failed() tells the tick side, which must end the run.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

namespace omniexec {

/// Lock-free SPSC ring of fixed-width rows. push() and pop() are wait-free.
class RowRing {
 public:
  RowRing(std::size_t width, std::size_t capacity_rows);
  /// Producer. False when full (nothing written).
  bool push(const double* row) noexcept;
  /// Producer-side view: a slot to fill in place, then commit(); nullptr
  /// when full.
  double* begin_push() noexcept;
  void commit_push() noexcept;
  /// Consumer. False when empty.
  bool pop(double* row) noexcept;
  std::size_t width() const noexcept { return width_; }
  std::size_t capacity() const noexcept { return capacity_; }
  std::size_t size() const noexcept;

 private:
  std::size_t width_;
  std::size_t capacity_;
  std::vector<double> data_;
  alignas(64) std::atomic<std::uint64_t> head_{0};  // next write (producer)
  std::uint64_t tail_seen_ = 0;  // producer only: the last tail_ it read (re-read only when the ring looks full)
  alignas(64) std::atomic<std::uint64_t> tail_{0};  // next read (consumer)
};

class Recorder {
 public:
  /// Opens `path` (truncating) and writes the header line. Throws
  /// std::runtime_error naming the file when it cannot.
  Recorder(const std::string& path, std::vector<std::string> columns, std::size_t capacity_rows);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Real-time: a slot of columns().size() doubles, or nullptr when the ring
  /// is full (the caller counts a drop or waits outside the tick).
  double* begin_row() noexcept { return ring_.begin_push(); }
  void commit_row() noexcept {
    ring_.commit_push();
    rows_pushed_.fetch_add(1, std::memory_order_relaxed);
  }
  bool full() const noexcept { return ring_.size() >= ring_.capacity(); }

  /// Drain everything and close the file. Idempotent. Returns false and sets
  /// error() when a write failed.
  bool close();
  /// Real-time: true once a write has failed (the writer thread has stopped;
  /// nothing pushed after that reaches the file). error() is then set.
  bool failed() const noexcept { return failed_.load(std::memory_order_acquire); }
  /// The reason of a failure: "<path>: <system error> (...)"; "" when none.
  /// Read it after failed() returned true, or after close().
  const std::string& error() const { return error_; }
  std::uint64_t rows_written() const { return rows_written_.load(); }
  const std::string& path() const { return path_; }

 private:
  void run();
  bool drain(std::string& buffer);
  void fail(const std::string& what, int err);
  std::string path_;
  std::vector<std::string> columns_;
  RowRing ring_;
  int fd_ = -1;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> failed_{false};
  std::uint64_t bytes_whole_ = 0;  // writer thread: file size after the last whole row
  std::atomic<std::uint64_t> rows_pushed_{0};
  std::atomic<std::uint64_t> rows_written_{0};
  bool closed_ = false;
  std::string error_;
};

}  // namespace omniexec
