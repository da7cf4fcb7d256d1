// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "omniexec/paths.hpp"

#include <dlfcn.h>

#include <filesystem>

namespace omniexec {
namespace fs = std::filesystem;

std::string data_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&data_dir), &info) == 0 || info.dli_fname == nullptr) return "";
  std::error_code ec;
  const fs::path lib = fs::weakly_canonical(fs::path(info.dli_fname), ec);
  const fs::path dir = lib.parent_path().parent_path() / "share" / "omniexec";
  return fs::is_directory(dir, ec) ? dir.string() : std::string();
}

std::string default_dds_config() {
  const std::string dir = data_dir();
  if (dir.empty()) return "";
  const fs::path file = fs::path(dir) / "dds" / "loopback.xml";
  std::error_code ec;
  return fs::is_regular_file(file, ec) ? file.string() : std::string();
}

}  // namespace omniexec
