// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
//
// What the libFuzzer harnesses (tests/fuzz/*_fuzz.cpp, docs/fuzzing.md) share:
// a private temporary folder (under $TMPDIR, removed at exit), the rule for
// exceptions (a documented refusal is fine, anything else is a bug: report
// and abort, so that libFuzzer keeps the input), and a check that aborts
// with a message.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <string_view>
#include <typeinfo>

#include <cxxabi.h>

namespace omniexec::fuzz {

/// The name of the dynamic type of `e` ("YAML::BadConversion").
inline std::string type_name(const std::exception& e) {
  int status = 0;
  char* name = abi::__cxa_demangle(typeid(e).name(), nullptr, nullptr, &status);
  std::string out = status == 0 && name ? name : typeid(e).name();
  std::free(name);
  return out;
}

/// A bug: print what and abort (libFuzzer saves the input as a crash).
[[noreturn]] inline void fail(const char* harness, const std::string& what) {
  std::fprintf(stderr, "\n%s fuzz harness: BUG: %s\n", harness, what.c_str());
  std::fflush(stderr);
  std::abort();
}

[[noreturn]] inline void unexpected_exception(const char* harness, const std::exception& e) {
  fail(harness, "an exception of type " + type_name(e) + " escaped (not a documented refusal): " + e.what());
}

#define OMNIEXEC_FUZZ_CHECK(harness, cond, what)                                    \
  do {                                                                              \
    if (!(cond)) ::omniexec::fuzz::fail(harness, std::string("check failed: ") + #cond + ": " + (what)); \
  } while (0)

/// A folder of this process's own under $TMPDIR (default /tmp), created on
/// first use and removed (with everything in it) at normal exit. The fuzz
/// tests point TMPDIR into the build folder, so nothing is written elsewhere.
inline const std::filesystem::path& temp_dir(const char* harness) {
  // Never destroyed: the exit handler below still needs it.
  static const std::filesystem::path* dir = [harness] {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/omniexec-fuzz-" + harness + "-XXXXXX";
    if (::mkdtemp(tmpl.data()) == nullptr) fail(harness, "cannot create a temporary folder " + tmpl);
    return new std::filesystem::path(tmpl);
  }();
  static const bool cleanup = [] {
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(*dir, ec);
    });
    return true;
  }();
  (void)cleanup;
  return *dir;
}

/// Write `text` to `path` (replacing it); abort on failure.
inline void write_file(const char* harness, const std::filesystem::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) fail(harness, "cannot write " + path.string());
}

/// Known bugs in code that is being fixed elsewhere, pending there: while
/// one is listed here (and its input under tests/fuzz/regressions/<harness>/
/// PENDING), the harness lets an exception that matches it pass, so that the
/// fuzz tests can run; OMNIEXEC_FUZZ_STRICT=1 in the environment treats it
/// as the bug it is. Remove the entry with the fix.
struct PendingBug {
  const char* type;     ///< type_name() of the exception
  const char* message;  ///< a part of what()
  const char* ref;      ///< the regression input
};

/// OMNIEXEC_FUZZ_VERBOSE=1: print every refusal (to see what inputs reach).
inline void refused(const std::exception& e) {
  static const bool on = [] {
    const char* s = std::getenv("OMNIEXEC_FUZZ_VERBOSE");
    return s != nullptr && std::string_view(s) == "1";
  }();
  if (on) std::fprintf(stderr, "refused: %s\n", e.what());
}

inline bool strict() {
  const char* s = std::getenv("OMNIEXEC_FUZZ_STRICT");
  return s != nullptr && std::string_view(s) == "1";
}

inline bool pending(std::span<const PendingBug> bugs, const std::exception& e) {
  if (strict()) return false;
  const std::string type = type_name(e);
  const std::string_view what = e.what();
  for (const PendingBug& b : bugs) {
    if (type == b.type && what.find(b.message) != std::string_view::npos) return true;
  }
  return false;
}

}  // namespace omniexec::fuzz
