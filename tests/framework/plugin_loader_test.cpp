#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tether/registry.hpp"
#include "tether/version.hpp"

using namespace tether;

TEST(PluginLoader, LoadsPluginsFromTheBuildTreeBesideLibtether) {
  auto dirs = PluginRegistry::default_search_path();
  ASSERT_FALSE(dirs.empty());
  EXPECT_NE(dirs.back().find("lib/tether"), std::string::npos);
  PluginRegistry::global().load_default();
  const PluginInfo* p = PluginRegistry::global().find("pass_through");
  ASSERT_NE(p, nullptr);
  EXPECT_NE(p->file.find("libtether_core_nodes.so"), std::string::npos);
  auto node = PluginRegistry::global().create("pass_through");
  ASSERT_NE(node, nullptr);
  Spec s;
  node->declare(s);
  EXPECT_EQ(s.inputs().size(), 1u);
}

TEST(PluginLoader, RefusesAPluginOfAnotherAbiNamingBothVersions) {
  PluginRegistry reg;  // a private registry would not see the global one's records
  auto& g = PluginRegistry::global();
  std::string file = std::string(TETHER_BINARY_DIR) + "/tests/abi_plugins/libabi_mismatch_plugin.so";
  ASSERT_TRUE(std::filesystem::exists(file)) << file;
  size_t before = g.errors().size();
  EXPECT_FALSE(g.load_file(file));
  ASSERT_EQ(g.errors().size(), before + 1);
  const LoadError& e = g.errors().back();
  EXPECT_NE(e.file.find("libabi_mismatch_plugin.so"), std::string::npos);
  EXPECT_NE(e.message.find("plugin 'from_the_future' was built against tether ABI version 999, "
                           "but this tether has ABI version " + std::to_string(TETHER_ABI_VERSION)),
            std::string::npos) << e.message;
  EXPECT_NE(e.message.find("rebuild"), std::string::npos);
  EXPECT_EQ(g.find("from_the_future"), nullptr);
}

TEST(PluginLoader, ALoadFailureShowsTheFileAndTheDlerrorText) {
  auto dir = std::filesystem::path(::testing::TempDir()) / "broken_plugins";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "libbroken.so") << std::string(256, 'x');  // not an ELF file
  auto& g = PluginRegistry::global();
  size_t before = g.errors().size();
  g.load_directory(dir.string());
  ASSERT_EQ(g.errors().size(), before + 1);
  const LoadError& e = g.errors().back();
  EXPECT_NE(e.file.find("libbroken.so"), std::string::npos);
  EXPECT_NE(e.message.find("cannot load plugin library: "), std::string::npos);
  EXPECT_NE(e.message.find("invalid ELF header"), std::string::npos) << e.message;
}
