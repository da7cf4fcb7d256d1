// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// Plugin loader: finds plugin libraries by name on a search path, checks the
// ABI and reads their declarations. Non-real-time.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "omniexec/plugin.hpp"

namespace omniexec {

class LoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A loaded plugin library. Keep it alive as long as any instance it made.
class LoadedPlugin {
 public:
  LoadedPlugin(void* handle, const PluginDescriptor* descriptor, std::string path);
  ~LoadedPlugin();
  LoadedPlugin(const LoadedPlugin&) = delete;
  LoadedPlugin& operator=(const LoadedPlugin&) = delete;

  const PluginDescriptor& descriptor() const { return *descriptor_; }
  const PluginSpec& spec() const { return spec_; }
  const std::string& path() const { return path_; }
  std::string name() const { return descriptor_->name; }
  /// New instances; throw LoadError if the kind does not match.
  std::unique_ptr<Task> create_task() const;
  std::unique_ptr<Plant> create_plant() const;

 private:
  void* handle_;
  const PluginDescriptor* descriptor_;
  PluginSpec spec_;
  std::string path_;
};

class PluginLoader {
 public:
  /// Folders searched in order: each entry of $OMNIEXEC_PLUGIN_PATH (colon
  /// separated), the plugin folder next to libomniexec (build tree or install
  /// tree: <libdir>/omniexec/plugins), then the configured install prefix.
  static std::vector<std::string> default_search_path();

  explicit PluginLoader(std::vector<std::string> search_path = default_search_path());

  /// Load by name ("pid", or "controller/pid" which also checks the
  /// category). Cached: the same name gives the same library. Throws
  /// LoadError naming the folders searched, the ABI versions, the missing
  /// symbol or the dlopen error.
  std::shared_ptr<LoadedPlugin> load(std::string_view name);
  /// Load one file by path (no caching). Refuses, before dlopen(), a file
  /// that someone else than root or this user could have written or
  /// replaced (trust_problem()).
  std::shared_ptr<LoadedPlugin> load_file(const std::string& path);
  /// "" when `path` and every folder above it can be written only by root
  /// or this user (group write allowed for the owner's private group; a
  /// sticky folder such as /tmp above, not as, the plugin's own folder);
  /// otherwise why not.
  static std::string trust_problem(const std::string& path);
  /// Every plugin library file found on the search path (first one wins for
  /// a name found twice), sorted by name.
  std::vector<std::string> find_all() const;

  const std::vector<std::string>& search_path() const { return search_path_; }
  /// The file name searched for a plugin name: omniexec_plugin_<name>.so
  static std::string file_name(std::string_view name);

 private:
  std::vector<std::string> search_path_;
  std::vector<std::pair<std::string, std::shared_ptr<LoadedPlugin>>> cache_;
};

}  // namespace omniexec
