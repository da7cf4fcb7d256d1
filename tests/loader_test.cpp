// Copyright 2026 omniexec authors. SPDX-License-Identifier: Apache-2.0
// The plugin loader: success and every refusal, with deliberately broken
// plugin libraries built next to this test (tests/plugins).
#include <gtest/gtest.h>

#include <filesystem>

#include "loader.hpp"
#include "support.hpp"

namespace omniexec {
namespace {

const std::string kTestPlugins = std::string(OMNIEXEC_BINARY_DIR) + "/tests/plugins";

std::string load_error(PluginLoader& loader, const std::string& name) {
  try {
    loader.load(name);
  } catch (const LoadError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Loader, LoadsByNameAndReadsTheDeclaration) {
  PluginLoader loader({kTestPlugins});
  auto lib = loader.load("relay");
  EXPECT_EQ(lib->name(), "relay");
  EXPECT_EQ(std::string(lib->descriptor().category), "test");
  EXPECT_EQ(std::string(lib->descriptor().version), "0.1.0");
  EXPECT_EQ(lib->descriptor().kind, PluginKind::Task);
  ASSERT_EQ(lib->spec().inputs().size(), 2u);
  EXPECT_EQ(lib->spec().inputs()[1].name, "aux");
  EXPECT_TRUE(lib->spec().inputs()[1].optional);
  EXPECT_EQ(lib->spec().outputs()[0].type, SignalType::Scalar);
  // Cached: the same library object.
  EXPECT_EQ(loader.load("relay").get(), lib.get());
  // The category form checks the category.
  EXPECT_EQ(loader.load("test/relay").get(), lib.get());
  EXPECT_NE(load_error(loader, "controller/relay").find("plugin 'relay' is a test, not a controller"),
            std::string::npos);
  auto task = lib->create_task();
  EXPECT_NE(task, nullptr);
  EXPECT_THROW(lib->create_plant(), LoadError);
}

TEST(Loader, NotFoundListsTheFoldersSearched) {
  PluginLoader loader({"/nonexistent/a", kTestPlugins});
  const std::string err = load_error(loader, "no_such_plugin");
  EXPECT_NE(err.find("plugin 'no_such_plugin' not found: no omniexec_plugin_no_such_plugin.so in "
                     "/nonexistent/a, " + kTestPlugins),
            std::string::npos) << err;
  EXPECT_NE(err.find("OMNIEXEC_PLUGIN_PATH"), std::string::npos) << err;
}

TEST(Loader, RefusesAbiMismatch) {
  PluginLoader loader({kTestPlugins});
  const std::string err = load_error(loader, "bad_abi");
  EXPECT_NE(err.find("was built for plugin ABI version " + std::to_string(kAbiVersion + 998) +
                     ", this executive has ABI version " + std::to_string(kAbiVersion)),
            std::string::npos) << err;
}

TEST(Loader, RefusesLibraryWithoutEntrySymbol) {
  PluginLoader loader({kTestPlugins});
  const std::string err = load_error(loader, "no_entry");
  EXPECT_NE(err.find("is not an omniexec plugin: it has no 'omniexec_plugin_entry' symbol"),
            std::string::npos) << err;
}

TEST(Loader, RefusesFileThatIsNotALibrary) {
  PluginLoader loader({kTestPlugins});
  const std::string err = load_error(loader, "not_a_library");
  EXPECT_NE(err.find("cannot load plugin library " + kTestPlugins + "/omniexec_plugin_not_a_library.so"),
            std::string::npos) << err;
}

TEST(Loader, RefusesNameMismatchBetweenFileAndDescriptor) {
  PluginLoader loader({kTestPlugins});
  const std::string err = load_error(loader, "wrong_name");
  EXPECT_NE(err.find("declares the name 'relay2', expected 'wrong_name'"), std::string::npos) << err;
}

TEST(Loader, RefusesInvalidNames) {
  PluginLoader loader({kTestPlugins});
  EXPECT_NE(load_error(loader, "../etc/passwd").find("is not valid"), std::string::npos);
  EXPECT_NE(load_error(loader, "").find("is not valid"), std::string::npos);
  EXPECT_NE(load_error(loader, "Relay").find("is not valid"), std::string::npos);
}

TEST(Loader, DefaultSearchPathHonoursEnvironmentThenLibraryFolder) {
  ::setenv("OMNIEXEC_PLUGIN_PATH", ("/first:" + kTestPlugins + "::/third").c_str(), 1);
  const auto path = PluginLoader::default_search_path();
  ASSERT_GE(path.size(), 4u);
  EXPECT_EQ(path[0], "/first");
  EXPECT_EQ(path[1], kTestPlugins);
  EXPECT_EQ(path[2], "/third");
  // Next: the plugin folder beside libomniexec, i.e. the build tree's.
  EXPECT_EQ(std::filesystem::weakly_canonical(path[3]),
            std::filesystem::weakly_canonical(std::string(OMNIEXEC_BINARY_DIR) + "/lib/omniexec/plugins"));
}

TEST(Loader, FindAllListsEveryCandidateOnce) {
  PluginLoader loader({kTestPlugins, kTestPlugins});
  const auto files = loader.find_all();
  std::vector<std::string> names;
  for (const auto& f : files) names.push_back(std::filesystem::path(f).filename().string());
  EXPECT_EQ(names, (std::vector<std::string>{
                       "omniexec_plugin_bad_abi.so", "omniexec_plugin_broken_controller.so",
                       "omniexec_plugin_burn.so", "omniexec_plugin_integrator.so", "omniexec_plugin_no_entry.so",
                       "omniexec_plugin_not_a_library.so", "omniexec_plugin_planted.so", "omniexec_plugin_relay.so",
                       "omniexec_plugin_source.so", "omniexec_plugin_watchdog.so", "omniexec_plugin_wrong_name.so"}));
}

}  // namespace
}  // namespace omniexec
