// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
#include "loader.hpp"

#include <dlfcn.h>
#include <grp.h>
#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "params.hpp"

namespace omniexec {
namespace fs = std::filesystem;

namespace {
constexpr std::string_view kPrefix = "omniexec_plugin_";
constexpr std::string_view kSuffix = ".so";

bool valid_name(std::string_view name) {
  if (name.empty()) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

std::string octal_mode(mode_t m) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%04o", static_cast<unsigned>(m & 07777));
  return buf;
}

// Group write permission is harmless when the group is the owner's own
// private group (same name as the owner, no other members): the Debian and
// Ubuntu user-private-group layout with umask 002.
bool private_group(uid_t owner, gid_t gid) {
  const struct passwd* pw = ::getpwuid(owner);
  const struct group* gr = ::getgrgid(gid);
  if (pw == nullptr || gr == nullptr || pw->pw_gid != gid) return false;
  if (std::string_view(gr->gr_name) != pw->pw_name) return false;
  return gr->gr_mem == nullptr || gr->gr_mem[0] == nullptr;
}

// Why `path` (a plugin file, or a folder on the way to it) could have been
// written by someone else than root or this user; "" when it could not.
// `leaf_folder`: the folder holding the plugin, where even the sticky bit
// does not help (anyone may add a new file to /tmp).
std::string unsafe_because(const fs::path& path, bool is_file, bool leaf_folder) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "";  // not there: nothing to trust
  const uid_t me = ::geteuid();
  if (st.st_uid != 0 && st.st_uid != me) {
    const struct passwd* pw = ::getpwuid(st.st_uid);
    return std::string(is_file ? "file " : "folder ") + path.string() + " is owned by " +
           (pw ? pw->pw_name : "uid " + std::to_string(st.st_uid)) + ", neither root nor you";
  }
  const bool sticky_ok = !is_file && !leaf_folder && (st.st_mode & S_ISVTX) != 0;
  if ((st.st_mode & S_IWOTH) != 0 && !sticky_ok) {
    return std::string(is_file ? "file " : "folder ") + path.string() + " is writable by others (mode " +
           octal_mode(st.st_mode) + ")";
  }
  if ((st.st_mode & S_IWGRP) != 0 && !sticky_ok && !private_group(st.st_uid, st.st_gid)) {
    const struct group* gr = ::getgrgid(st.st_gid);
    return std::string(is_file ? "file " : "folder ") + path.string() + " is writable by group " +
           (gr ? gr->gr_name : std::to_string(st.st_gid)) + " (mode " + octal_mode(st.st_mode) + ")";
  }
  return "";
}

std::string join(const std::vector<std::string>& v, std::string_view sep) {
  std::string out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) out += sep;
    out += v[i];
  }
  return out;
}
}  // namespace

LoadedPlugin::LoadedPlugin(void* handle, const PluginDescriptor* descriptor, std::string path)
    : handle_(handle), descriptor_(descriptor), path_(std::move(path)) {
  descriptor_->describe(spec_);
  for (const auto& p : spec_.params()) {
    if (const std::string why = declaration_problem(p); !why.empty()) {
      throw LoadError("plugin library " + path_ + " declares " + why);
    }
  }
}

LoadedPlugin::~LoadedPlugin() {
  // Libraries stay mapped until process exit: a plugin may have registered
  // thread-local destructors or atexit handlers that must not dangle.
  (void)handle_;
}

std::unique_ptr<Task> LoadedPlugin::create_task() const {
  if (descriptor_->kind != PluginKind::Task || descriptor_->create_task == nullptr) {
    throw LoadError("plugin '" + name() + "' is a " + to_string(descriptor_->kind) +
                    " plugin, not a task (" + path_ + ")");
  }
  return std::unique_ptr<Task>(descriptor_->create_task());
}

std::unique_ptr<Plant> LoadedPlugin::create_plant() const {
  if (descriptor_->kind != PluginKind::Plant || descriptor_->create_plant == nullptr) {
    throw LoadError("plugin '" + name() + "' is a " + to_string(descriptor_->kind) +
                    " plugin, not a plant (" + path_ + ")");
  }
  return std::unique_ptr<Plant>(descriptor_->create_plant());
}

std::vector<std::string> PluginLoader::default_search_path() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("OMNIEXEC_PLUGIN_PATH"); env != nullptr && *env != '\0') {
    std::string_view rest(env);
    while (!rest.empty()) {
      auto pos = rest.find(':');
      std::string_view item = rest.substr(0, pos);
      if (!item.empty()) dirs.emplace_back(item);
      if (pos == std::string_view::npos) break;
      rest.remove_prefix(pos + 1);
    }
  }
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&PluginLoader::default_search_path), &info) != 0 &&
      info.dli_fname != nullptr) {
    std::error_code ec;
    fs::path lib = fs::weakly_canonical(fs::path(info.dli_fname), ec);
    dirs.push_back((lib.parent_path() / "omniexec" / "plugins").string());
  }
  dirs.emplace_back(OMNIEXEC_INSTALL_PLUGIN_DIR);
  // Drop duplicates, keeping the first occurrence.
  std::vector<std::string> unique;
  for (auto& d : dirs) {
    if (std::find(unique.begin(), unique.end(), d) == unique.end()) unique.push_back(d);
  }
  return unique;
}

PluginLoader::PluginLoader(std::vector<std::string> search_path)
    : search_path_(std::move(search_path)) {}

std::string PluginLoader::file_name(std::string_view name) {
  return std::string(kPrefix) + std::string(name) + std::string(kSuffix);
}

std::shared_ptr<LoadedPlugin> PluginLoader::load(std::string_view full_name) {
  std::string_view category;
  std::string_view name = full_name;
  if (auto slash = full_name.find('/'); slash != std::string_view::npos) {
    category = full_name.substr(0, slash);
    name = full_name.substr(slash + 1);
  }
  if (!valid_name(name)) {
    throw LoadError("plugin name '" + std::string(full_name) +
                    "' is not valid: use lower-case letters, digits and '_' (e.g. 'pid' or "
                    "'controller/pid')");
  }
  for (auto& [n, lib] : cache_) {
    if (n == name) {
      if (!category.empty() && category != lib->descriptor().category) {
        throw LoadError("plugin '" + std::string(name) + "' is a " + lib->descriptor().category +
                        ", not a " + std::string(category) + " (" + lib->path() + ")");
      }
      return lib;
    }
  }
  std::string file = file_name(name);
  for (const auto& dir : search_path_) {
    fs::path candidate = fs::path(dir) / file;
    std::error_code ec;
    if (!fs::exists(candidate, ec)) continue;
    auto lib = load_file(candidate.string());
    if (lib->name() != name) {
      throw LoadError("plugin file " + candidate.string() + " declares the name '" + lib->name() +
                      "', expected '" + std::string(name) + "'");
    }
    if (!category.empty() && category != lib->descriptor().category) {
      throw LoadError("plugin '" + std::string(name) + "' is a " + lib->descriptor().category +
                      ", not a " + std::string(category) + " (" + lib->path() + ")");
    }
    cache_.emplace_back(std::string(name), lib);
    return lib;
  }
  std::ostringstream msg;
  msg << "plugin '" << full_name << "' not found: no " << file << " in "
      << (search_path_.empty() ? std::string("(empty search path)") : join(search_path_, ", "))
      << " (set OMNIEXEC_PLUGIN_PATH to add folders; `omniexec plugins` lists what is found)";
  throw LoadError(msg.str());
}

std::string PluginLoader::trust_problem(const std::string& path) {
  std::error_code ec;
  const fs::path file = fs::weakly_canonical(fs::absolute(path, ec), ec);
  if (std::string why = unsafe_because(file, true, false); !why.empty()) return why;
  bool leaf = true;
  for (fs::path dir = file.parent_path();; dir = dir.parent_path()) {
    if (std::string why = unsafe_because(dir, false, leaf); !why.empty()) return why;
    leaf = false;
    if (dir == dir.root_path() || dir.empty()) break;
  }
  return "";
}

std::shared_ptr<LoadedPlugin> PluginLoader::load_file(const std::string& path) {
  // Before dlopen(): a library's constructors run as soon as it is mapped,
  // so one that someone else could have planted is never opened (the rule
  // of ssh's StrictModes and sudo's plugin loader).
  if (std::string why = trust_problem(path); !why.empty()) {
    throw LoadError("refused plugin library " + path + ": " + why +
                    "; plugins are loaded only from files and folders that no one but root and "
                    "you can write (docs/architecture.md, \"The plugin host and loader\")");
  }
  dlerror();
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* err = dlerror();
    throw LoadError("cannot load plugin library " + path + ": " + (err ? err : "unknown error"));
  }
  dlerror();
  void* sym = dlsym(handle, kPluginEntrySymbol);
  if (sym == nullptr) {
    dlclose(handle);
    throw LoadError("library " + path + " is not an omniexec plugin: it has no '" +
                    std::string(kPluginEntrySymbol) +
                    "' symbol (register the class with OMNIEXEC_REGISTER_TASK or "
                    "OMNIEXEC_REGISTER_PLANT)");
  }
  using Entry = const PluginDescriptor* (*)();
  const PluginDescriptor* d = reinterpret_cast<Entry>(sym)();
  if (d == nullptr) {
    dlclose(handle);
    throw LoadError("plugin library " + path + ": entry point returned no descriptor");
  }
  // Copy what the messages need before dlclose() unmaps the descriptor.
  // abi_version is the first member in every ABI version, so it is safe to
  // read whatever the plugin was built against; the rest only when it matches.
  const std::uint32_t abi = d->abi_version;
  if (abi != kAbiVersion) {
    dlclose(handle);
    throw LoadError("plugin library " + path + " was built for plugin ABI version " +
                    std::to_string(abi) + ", this executive has ABI version " +
                    std::to_string(kAbiVersion) + ": rebuild the plugin against these headers");
  }
  const std::uint32_t layout = d->signal_layout;
  if (layout != signal_layout_hash()) {
    dlclose(handle);
    throw LoadError("plugin library " + path +
                    " was built against different signal definitions (layout hash " +
                    std::to_string(layout) + ", expected " +
                    std::to_string(signal_layout_hash()) + "): rebuild the plugin");
  }
  if (d->name == nullptr || !valid_name(d->name) || d->describe == nullptr ||
      d->category == nullptr || d->version == nullptr ||
      (d->kind == PluginKind::Task) != (d->create_task != nullptr) ||
      (d->kind == PluginKind::Plant) != (d->create_plant != nullptr)) {
    dlclose(handle);
    throw LoadError("plugin library " + path + " has an incomplete or invalid descriptor");
  }
  try {
    return std::make_shared<LoadedPlugin>(handle, d, path);
  } catch (const LoadError&) {
    throw;
  } catch (const std::exception& e) {
    throw LoadError("plugin library " + path + ": describe() failed: " + e.what());
  }
}

std::vector<std::string> PluginLoader::find_all() const {
  std::vector<std::string> names;
  std::vector<std::string> files;
  for (const auto& dir : search_path_) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> here;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      const std::string f = entry.path().filename().string();
      if (f.size() > kPrefix.size() + kSuffix.size() && f.starts_with(kPrefix) &&
          f.ends_with(kSuffix)) {
        here.push_back(entry.path());
      }
    }
    std::sort(here.begin(), here.end());
    for (const auto& p : here) {
      std::string f = p.filename().string();
      std::string n = f.substr(kPrefix.size(), f.size() - kPrefix.size() - kSuffix.size());
      if (std::find(names.begin(), names.end(), n) != names.end()) continue;
      names.push_back(n);
      files.push_back(p.string());
    }
  }
  return files;
}

}  // namespace omniexec
