// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Test plugin "planted": what an attacker would put on a writable plugin
// folder. Its library constructor runs as soon as the library is mapped
// (before any check the loader could do after dlopen), and creates the file
// named by $OMNIEXEC_TEST_PLANTED_MARKER, so a test can see whether the
// loader opened it at all. Otherwise a harmless task.
#include <fcntl.h>
#include <unistd.h>

#include <cstdlib>

#include "omniexec/plugin.hpp"

namespace {

__attribute__((constructor)) void planted_constructor() {
  if (const char* marker = std::getenv("OMNIEXEC_TEST_PLANTED_MARKER")) {
    const int fd = ::open(marker, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) ::close(fd);
  }
}

class Planted final : public omniexec::Task {
 public:
  static void describe(omniexec::PluginSpec& spec) {
    spec.description("test task whose library constructor leaves a marker file");
    spec.output<omniexec::Scalar>("out", "always 0");
  }
  void configure(const omniexec::Params&, const omniexec::Ports& ports,
                 const omniexec::ConfigContext&) override {
    out_ = &ports.output<omniexec::Scalar>("out");
  }
  void step(const omniexec::StepContext&) noexcept override { out_->value = 0; }

 private:
  omniexec::Scalar* out_ = nullptr;
};
}  // namespace

OMNIEXEC_REGISTER_TASK(Planted, "planted", "test", "0.1.0")
