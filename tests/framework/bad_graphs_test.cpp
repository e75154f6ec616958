// The corpus of bad graph files: each file lists, in `# expect:` lines, the errors that
// validation must report for it. Every expected error must appear and every reported error
// must be expected.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tether/graph.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<std::string> expectations(const fs::path& file) {
  std::ifstream f(file);
  std::vector<std::string> out;
  std::string line;
  const std::string tag = "# expect: ";
  while (std::getline(f, line))
    if (line.rfind(tag, 0) == 0) out.push_back(line.substr(tag.size()));
  return out;
}

bool matches(const std::string& diagnostic, const std::string& expect) {
  auto at = diagnostic.find(expect);
  // "4:3: ..." must be the line and column, not the tail of "14:3: ...".
  while (at != std::string::npos && isdigit(static_cast<unsigned char>(expect[0])) && at > 0 &&
         diagnostic[at - 1] != ':')
    at = diagnostic.find(expect, at + 1);
  return at != std::string::npos;
}

class BadGraph : public ::testing::TestWithParam<std::string> {};

TEST_P(BadGraph, ReportsExactlyTheExpectedErrors) {
  fs::path file = fs::path(TETHER_SOURCE_DIR) / "tests/framework/bad_graphs" / GetParam();
  auto expected = expectations(file);
  ASSERT_FALSE(expected.empty()) << file << " has no '# expect:' line";
  tether::PluginRegistry::global().load_default();
  tether::Diagnostics d;
  auto g = tether::load_graph(file.string(), {}, tether::PluginRegistry::global(), d);
  EXPECT_EQ(g, nullptr);
  std::string all = d.format();
  for (const auto& e : expected) {
    bool found = false;
    for (const auto& item : d.items()) found |= matches(item.format(), e);
    EXPECT_TRUE(found) << "expected: " << e << "\nreported:\n" << all;
  }
  for (const auto& item : d.items()) {
    bool wanted = false;
    for (const auto& e : expected) wanted |= matches(item.format(), e);
    EXPECT_TRUE(wanted) << "unexpected: " << item.format();
    EXPECT_FALSE(item.where.file.empty()) << item.format();
    EXPECT_GT(item.where.line, 0) << "no line: " << item.format();
  }
}

std::vector<std::string> corpus() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(fs::path(TETHER_SOURCE_DIR) / "tests/framework/bad_graphs"))
    if (e.path().extension() == ".yaml") names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadGraph, ::testing::ValuesIn(corpus()),
                         [](const auto& info) {
                           std::string n = info.param.substr(0, info.param.size() - 5);
                           for (auto& c : n) if (!isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace
