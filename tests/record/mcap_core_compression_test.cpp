// Compressed chunks from a writer no one here wrote: @mcap/core's McapWriter with the npm
// codecs its users plug into `compressChunk` (lz4js for lz4 frames, @foxglove/wasm-zstd for
// zstd), 400 messages on three channels in 15 chunks, some of them 200 kB of one letter. Our
// reader must give back every message equal: topic, sequence, both times and the payload bytes.
// npm installs the packages into <build>/record-npm-compression on first use; the test is
// skipped, saying why, only when node or the npm registry cannot be reached.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "shell.hpp"
#include <tether/base64.hpp>
#include "mcap_reader.hpp"
#include "test_files.hpp"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kNpmDir = std::string(TETHER_BINARY_DIR) + "/record-npm-compression";
const std::string kScript =
    std::string(TETHER_SOURCE_DIR) + "/tests/record/mcap_core_write_compressed.js";

using tether_test::Shell;
using tether_test::sh;

// Empty when the packages are ready, else why they are not.
std::string ensure_packages() {
  const std::vector<std::string> ready = {"node_modules/@mcap/core/package.json",
                                          "node_modules/lz4js/package.json",
                                          "node_modules/@foxglove/wasm-zstd/package.json"};
  auto all_there = [&] {
    for (const std::string& r : ready)
      if (!fs::exists(kNpmDir + "/" + r)) return false;
    return true;
  };
  if (all_there()) return "";
  if (sh("node --version").status != 0) return "node is not installed";
  fs::create_directories(kNpmDir);
  std::string test;
  for (const std::string& r : ready) test += (test.empty() ? "" : " && ") + std::string("[ -e ") + r + " ]";
  // flock: test cases may run in parallel and must not install twice at once.
  const Shell s = sh("cd '" + kNpmDir + "' && flock install.lock sh -c '" + test +
                     " || timeout 300 npm install --no-audit --no-fund --no-save --loglevel=error "
                     "@mcap/core@2 lz4js@0.2.0 @foxglove/wasm-zstd@1.0.1'");
  if (s.status != 0 || !all_there())
    return "npm could not install @mcap/core, lz4js and @foxglove/wasm-zstd (registry "
           "unreachable?): " + s.out;
  return "";
}

}  // namespace

class McapCoreCompressed : public ::testing::TestWithParam<std::string> {};

TEST_P(McapCoreCompressed, EveryMessageReadsBackEqual) {
  const std::string why = ensure_packages();
  if (!why.empty()) GTEST_SKIP() << why;
  const std::string c = GetParam();
  const std::string path = rtest::temp_path("core_" + c + ".mcap");
  const std::string expected_path = rtest::temp_path("core_" + c + ".jsonl");
  const Shell s = sh("NODE_PATH='" + kNpmDir + "/node_modules' node '" + kScript + "' '" + path +
                     "' '" + expected_path + "' " + c);
  ASSERT_EQ(s.status, 0) << s.out;
  std::string text = s.out;
  while (!text.empty() && text.back() == '\n') text.pop_back();
  const json written = json::parse(text.substr(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1));
  // The chunks really are compressed as asked (and @mcap/core read its own log back).
  ASSERT_EQ(written["chunks"], 15) << written.dump();
  EXPECT_EQ(written["compressions"][c], 15) << written.dump();

  const tether::record::McapReader r(path);
  EXPECT_TRUE(r.status().complete) << r.status().problem;
  EXPECT_FALSE(r.status().damaged);
  EXPECT_EQ(r.library(), "@mcap/core " + c);
  ASSERT_EQ(r.channels().size(), 3u);
  EXPECT_EQ(r.find_topic("/blob")->metadata.at("k"), "v");
  EXPECT_EQ(r.schema_of(*r.find_topic("/measurement"))->name, "tether.Target");
  EXPECT_EQ(r.schema_of(*r.find_topic("/raw")), nullptr);

  std::ifstream expected(expected_path);
  std::vector<json> want;
  for (std::string line; std::getline(expected, line);)
    if (!line.empty()) want.push_back(json::parse(line));
  ASSERT_EQ(want.size(), 400u);
  ASSERT_EQ(r.messages().size(), want.size());
  EXPECT_EQ(r.status().intact_messages, want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    const tether::record::McapMessageRef& m = r.messages()[i];
    SCOPED_TRACE("message " + std::to_string(i));
    EXPECT_EQ(r.channels().at(m.channel_id).topic, want[i]["topic"].get<std::string>());
    EXPECT_EQ(m.sequence, want[i]["sequence"].get<uint32_t>());
    EXPECT_EQ(std::to_string(m.log_time), want[i]["log_time"].get<std::string>());
    EXPECT_EQ(std::to_string(m.publish_time), want[i]["publish_time"].get<std::string>());
    ASSERT_EQ(r.read_data(m), tether::msgs::base64_decode(want[i]["data"].get<std::string>()));
  }
  // The one-call API too, in log-time order.
  const auto msgs = tether::record::read_channel(path, "/measurement");
  ASSERT_EQ(msgs.size(), 134u);
  for (size_t i = 0; i < msgs.size(); ++i) EXPECT_EQ(msgs[i].sequence, 3 * i);
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapCoreCompressed, ::testing::Values("none", "lz4", "zstd"));
