#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>

#include "tether/message_registry.hpp"
#include "tether/registry.hpp"
#include "tether/version.hpp"

using namespace tether;

namespace {

// The test plugins of tests/framework/CMakeLists.txt, one folder per case.
std::string loader_plugins(const std::string& dir) {
  return std::string(TETHER_BINARY_DIR) + "/tests/loader_plugins/" + dir;
}

std::string canonical(const std::string& path) {
  return std::filesystem::canonical(path).string();
}

// tether's own plugin folder, beside libtether: where the built-in pass_through comes from.
std::string tether_folder() {
  return canonical(PluginRegistry::default_search_path().back());
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

using Check = std::function<std::string(const PluginRegistry&, const std::string& log)>;

// The global registry loads its default search path once per process, so each case runs in a
// fresh copy of this test program (a "threadsafe" death test re-runs it): TETHER_PLUGIN_PATH
// is `plugin_path`, the defaults are loaded with every warning captured (warnings are shown
// without -v), and `check` says what was wrong, or nothing.
void load_defaults_in_a_fresh_process(const std::string& plugin_path, const Check& check) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        setenv("TETHER_PLUGIN_PATH", plugin_path.c_str(), 1);
        std::ostringstream log;
        auto logger = std::make_shared<spdlog::logger>(
            "capture", std::make_shared<spdlog::sinks::ostream_sink_st>(log));
        logger->set_level(spdlog::level::warn);
        spdlog::set_default_logger(logger);
        auto& reg = PluginRegistry::global();
        reg.load_default();
        std::string problem = check(reg, log.str());
        if (!problem.empty()) {
          std::cerr << problem << "\nlog:\n" << log.str() << "errors:\n";
          for (const auto& e : reg.errors()) std::cerr << e.file << ": " << e.message << "\n";
        }
        std::exit(problem.empty() ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace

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

TEST(PluginLoader, TwoFilesRegisteringOneNameIsAnErrorNamingBoth) {
  std::string dir = loader_plugins("duplicate");
  ASSERT_TRUE(std::filesystem::exists(dir + "/libduplicate_second.so")) << dir;
  std::string first = canonical(dir + "/libduplicate_first.so");
  std::string second = canonical(dir + "/libduplicate_second.so");
  load_defaults_in_a_fresh_process(dir, [&](const PluginRegistry& reg, const std::string&) {
    const LoadError* dup = nullptr;
    for (const auto& e : reg.errors())
      if (has(e.message, "'duplicate_node'")) dup = &e;
    if (!dup) return std::string("no error for the name registered twice");
    if (dup->file != second) return "the error is not on the second file: " + dup->file;
    if (!has(dup->message, "registered by both " + first + " and " + second))
      return "the error does not name both files: " + dup->message;
    const PluginInfo* p = reg.find("duplicate_node");
    if (!p || p->file != first) return std::string("the first file's plugin is not the one kept");
    if (!reg.find("pass_through")) return std::string("tether's own plugins were not loaded");
    return std::string();
  });
}

TEST(PluginLoader, APluginPathPluginShadowsATetherOneWithAWarningNotAnError) {
  std::string dir = loader_plugins("shadow_name");
  ASSERT_TRUE(std::filesystem::exists(dir + "/libshadowing_pass_through.so")) << dir;
  std::string mine = canonical(dir + "/libshadowing_pass_through.so");
  std::string theirs = tether_folder() + "/libtether_core_nodes.so";
  load_defaults_in_a_fresh_process(dir, [&](const PluginRegistry& reg, const std::string& log) {
    for (const auto& e : reg.errors())
      if (has(e.message, "pass_through")) return "an error: " + e.message;
    const PluginInfo* p = reg.find("pass_through");
    if (!p || p->file != mine) return std::string("the TETHER_PLUGIN_PATH pass_through lost");
    const PluginInfo* other = reg.find("null_sink");  // the rest of that file still loads
    if (!other || other->file != theirs) return std::string("null_sink not loaded from " + theirs);
    if (!has(log, "plugin 'pass_through' of " + theirs + " is shadowed by the one of " + mine))
      return std::string("no warning naming both files");
    return std::string();
  });
}

TEST(PluginLoader, APluginPathPluginWinsWhicheverFolderIsLoadedFirst) {
  std::string dir = loader_plugins("shadow_name");
  std::string mine = canonical(dir + "/libshadowing_pass_through.so");
  load_defaults_in_a_fresh_process("", [&](const PluginRegistry&, const std::string& log) {
    if (has(log, "shadowed")) return std::string("a warning before the path was loaded");
    setenv("TETHER_PLUGIN_PATH", dir.c_str(), 1);
    auto& reg = PluginRegistry::global();  // tether's folder (loaded already), then the path's
    reg.load_directory(dir);
    for (const auto& e : reg.errors())
      if (has(e.message, "pass_through")) return "an error: " + e.message;
    const PluginInfo* p = reg.find("pass_through");
    if (!p || p->file != mine) return std::string("the TETHER_PLUGIN_PATH pass_through lost");
    return std::string();
  });
}

TEST(PluginLoader, AFileOfTheSameNameEarlierInThePathShadowsTheTetherOneWithAWarning) {
  std::string dir = loader_plugins("shadow_file");
  ASSERT_TRUE(std::filesystem::exists(dir + "/libtether_core_nodes.so")) << dir;
  std::string mine = canonical(dir + "/libtether_core_nodes.so");
  std::string theirs = tether_folder() + "/libtether_core_nodes.so";
  load_defaults_in_a_fresh_process(dir, [&](const PluginRegistry& reg, const std::string& log) {
    for (const auto& e : reg.errors())
      if (has(e.file, "libtether_core_nodes.so")) return "an error: " + e.message;
    const PluginInfo* p = reg.find("core_nodes_stand_in");
    if (!p || p->file != mine) return std::string("the stand-in file was not loaded");
    if (reg.find("pass_through")) return std::string("the shadowed file was loaded too");
    if (!has(log, theirs + " not loaded: it is shadowed by " + mine))
      return std::string("no warning naming both files");
    return std::string();
  });
}

TEST(PluginLoader, AnUndefinedSymbolIsNamedDemangledBesideTheMangledName) {
  std::string file = loader_plugins("undefined") + "/libundefined_symbol_plugin.so";
  ASSERT_TRUE(std::filesystem::exists(file)) << file;
  auto& g = PluginRegistry::global();
  size_t before = g.errors().size();
  EXPECT_FALSE(g.load_file(file));
  ASSERT_EQ(g.errors().size(), before + 1);
  const LoadError& e = g.errors().back();
  EXPECT_NE(e.file.find("libundefined_symbol_plugin.so"), std::string::npos);
  EXPECT_NE(e.message.find("cannot load plugin library: "), std::string::npos) << e.message;
  EXPECT_NE(e.message.find("undefined symbol: _ZN11tether_test18missing_on_purposeEid"),
            std::string::npos) << e.message;
  EXPECT_NE(e.message.find("tether_test::missing_on_purpose(int, double)"), std::string::npos)
      << e.message;
  EXPECT_EQ(g.find("calls_a_missing_function"), nullptr);
}

// Two plugins that each define the struct of message type "LayoutProbe", with other layouts
// (one built against older headers): the second is refused, naming both files and layouts.
TEST(PluginLoader, TwoLayoutsOfOneMessageTypeAreALoadErrorNamingBothFilesAndLayouts) {
  const std::string dir = loader_plugins("layout");
  ASSERT_TRUE(std::filesystem::exists(dir + "/liblayout_second.so")) << dir;
  const std::string first = canonical(dir + "/liblayout_first.so");
  const std::string second = canonical(dir + "/liblayout_second.so");
  auto& g = PluginRegistry::global();
  const size_t before = g.errors().size();
  EXPECT_TRUE(g.load_file(first));
  ASSERT_EQ(g.errors().size(), before) << g.errors().back().message;
  EXPECT_FALSE(g.load_file(second));
  ASSERT_EQ(g.errors().size(), before + 1);
  const LoadError& e = g.errors().back();
  EXPECT_EQ(e.file, second);
  EXPECT_TRUE(has(e.message, "message type 'LayoutProbe' is registered by " + first +
                                 " as probe::Reading (8 bytes, align 4) and by " + second +
                                 " as probe::Reading (24 bytes, align 8)"))
      << e.message;
  EXPECT_TRUE(has(e.message, "TETHER_MESSAGE_TYPE")) << e.message;  // how to fix it
  // The first file's layout is the one kept.
  const MessageType* t = MessageRegistry::global().find("LayoutProbe");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->layout.size, 8u);
  EXPECT_EQ(t->registered_by, first);
}

// An exception out of a TETHER_MESSAGE_CODECS function (run while the file is loaded) is a
// load error of that file, not the end of the process.
TEST(PluginLoader, AThrowingMessageCodecsFunctionIsALoadErrorOfItsFile) {
  const std::string file = canonical(loader_plugins("layout") + "/libthrowing_codecs.so");
  auto& g = PluginRegistry::global();
  const size_t before = g.errors().size();
  EXPECT_FALSE(g.load_file(file));
  ASSERT_EQ(g.errors().size(), before + 1);
  const LoadError& e = g.errors().back();
  EXPECT_EQ(e.file, file);
  EXPECT_TRUE(has(e.message,
                  "message codecs register_throwing_probe failed to register: the schema file of "
                  "ThrowingProbe is missing"))
      << e.message;
  // The error went to this file alone: none is left for the next one.
  EXPECT_TRUE(MessageRegistry::global().take_errors().empty());
}
