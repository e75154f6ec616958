// Our logs read by a reader no one here wrote: @mcap/core, the reference TypeScript reader,
// on the machine's Node.js. npm installs it into the build folder on first use.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <vector>
#include <memory>
#include <nlohmann/json.hpp>

#include "shell.hpp"
#include "mcap_reader.hpp"
#include "record_test_nodes.hpp"
#include "test_files.hpp"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kNpmDir = std::string(TETHER_BINARY_DIR) + "/record-npm";
const std::string kScript = std::string(TETHER_SOURCE_DIR) + "/tests/record/mcap_core_check.js";

using tether_test::Shell;
using tether_test::sh;

// Empty when @mcap/core is ready, else why it is not (node or the npm registry unreachable).
std::string ensure_mcap_core() {
  // The chunk codecs too: the recorder compresses its chunks (zstd by default).
  const std::vector<std::string> ready = {
      "node_modules/@mcap/core/package.json", "node_modules/@foxglove/schemas/package.json",
      "node_modules/lz4js/package.json", "node_modules/@foxglove/wasm-zstd/package.json"};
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
                     "@mcap/core@2 @foxglove/schemas@2.1.0 lz4js@0.2.0 @foxglove/wasm-zstd@1.0.1'");
  if (s.status != 0 || !all_there())
    return "npm could not install @mcap/core, @foxglove/schemas, lz4js and @foxglove/wasm-zstd "
           "(registry unreachable?): " + s.out;
  return "";
}

json check_with_mcap_core(const std::string& path) {
  const Shell s = sh("NODE_PATH='" + kNpmDir + "/node_modules' node '" + kScript + "' '" + path + "'");
  // The script's report is its last line.
  std::string text = s.out;
  while (!text.empty() && text.back() == '\n') text.pop_back();
  const std::string last = text.substr(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
  try {
    return json::parse(last);
  } catch (const json::exception&) {
    ADD_FAILURE() << "mcap_core_check.js printed no JSON report:\n" << s.out;
    return json{{"errors", {"no report"}}, {"done", false}, {"total", -1}};
  }
}

void record(const std::string& path, const std::string& format, int frames,
            const std::string& more_params = "") {
  rtest::script() = rtest::make_script(frames);
  rtest::fail_after() = -1;
  std::string yaml =
      "nodes:\n  src: {plugin: rt_script_source}\n  rec: {plugin: mcap_recorder, params: {path: '" +
      path + "', image_format: " + format + more_params +
      ", topics: [/camera, /depth, /target, /window, /estimate, /velocity, /pantilt, /odometry,"
      " /truth]}}\nedges:\n";
  for (int p = 0; p < rtest::kPorts; ++p)
    yaml += std::string("  - src.") + rtest::port_name(p) + " -> rec.in" + std::to_string(p) + "\n";
  std::string err;
  ASSERT_TRUE(rtest::run_graph_yaml(yaml, true, &err)) << err;
}

}  // namespace

class McapCoreReader : public ::testing::TestWithParam<std::string> {};

TEST_P(McapCoreReader, ReadsEveryRecordAndMessageOfOurLog) {
  const std::string why = ensure_mcap_core();
  if (!why.empty()) GTEST_SKIP() << why;
  const std::string path = rtest::temp_path("core_" + GetParam() + ".mcap");
  record(path, GetParam(), 8);
  const tether::record::McapReader ours(path);
  ASSERT_TRUE(ours.status().complete);

  const json out = check_with_mcap_core(path);
  EXPECT_TRUE(out["errors"].empty()) << out.dump(2);
  EXPECT_TRUE(out["done"].get<bool>()) << out.dump(2);
  EXPECT_EQ(out["total"], ours.messages().size());
  // The indexed reader found the chunk indexes and read every message through them.
  EXPECT_EQ(out["indexed_total"], ours.messages().size()) << out.dump(2);
  EXPECT_TRUE(out["indexed_ordered"].get<bool>());
  EXPECT_GE(out["chunk_indexes"].get<int>(), 1);
  EXPECT_EQ(out["chunk_compressions"]["zstd"], out["chunk_indexes"]);
  EXPECT_EQ(out["records"]["Header"], 1);
  EXPECT_EQ(out["records"]["Footer"], 1);
  EXPECT_EQ(out["records"]["DataEnd"], 1);
  EXPECT_EQ(out["records"]["Message"], ours.messages().size());
  // Schemas and channels appear in the data section and again in the summary.
  EXPECT_EQ(out["records"]["Schema"], 2 * ours.schemas().size());
  EXPECT_EQ(out["records"]["Channel"], 2 * ours.channels().size());
  const bool raw = GetParam() == "raw";
  EXPECT_EQ(out["images"], raw ? 0 : 8);
  EXPECT_EQ(out["raw_images"], (raw ? 8 : 0) + 2);  // + depth frames 0 and 4
  std::map<std::string, size_t> counts;
  for (const auto& m : ours.messages()) ++counts[ours.channels().at(m.channel_id).topic];
  for (const auto& [topic, n] : counts) {
    EXPECT_EQ(out["messages"][topic], n) << topic;
    EXPECT_EQ(out["statistics"]["channelMessageCounts"][topic], n) << topic;
  }
  EXPECT_EQ(out["statistics"]["messageCount"], ours.messages().size());
  EXPECT_EQ(out["statistics"]["messageStartTime"], std::to_string(ours.messages().front().log_time));
  EXPECT_EQ(out["library"], "tether-record");
}

INSTANTIATE_TEST_SUITE_P(ImageFormats, McapCoreReader, ::testing::Values("jpeg", "png", "raw"));

// Each chunk compression the recorder writes, with small chunks so that there are many: the
// indexed reader finds every chunk index, reads every message through them in log-time order,
// and a seek to the middle third gives exactly the messages of that range.
class McapCoreIndexed : public ::testing::TestWithParam<std::string> {};

TEST_P(McapCoreIndexed, FindsTheIndexOfEachCompression) {
  const std::string why = ensure_mcap_core();
  if (!why.empty()) GTEST_SKIP() << why;
  const std::string path = rtest::temp_path("core_indexed_" + GetParam() + ".mcap");
  record(path, "raw", 12, ", compression: " + GetParam() + ", chunk_size: 65536");
  const tether::record::McapReader ours(path);
  ASSERT_TRUE(ours.status().complete) << ours.status().problem;
  ASSERT_EQ(ours.chunk_compressions().size(), 1u);
  const uint64_t chunks = ours.chunk_compressions().at(GetParam());
  EXPECT_GE(chunks, 3u);

  const json out = check_with_mcap_core(path);
  EXPECT_TRUE(out["errors"].empty()) << out.dump(2);
  EXPECT_EQ(out["chunk_indexes"], chunks) << out.dump(2);
  EXPECT_EQ(out["chunk_compressions"][GetParam()], chunks);
  EXPECT_EQ(out["indexed_total"], ours.messages().size());
  EXPECT_TRUE(out["indexed_ordered"].get<bool>());
  const uint64_t from = std::stoull(out["seek"]["start"].get<std::string>());
  const uint64_t to = std::stoull(out["seek"]["end"].get<std::string>());
  size_t want = 0;
  for (const auto& m : ours.messages()) want += m.log_time >= from && m.log_time <= to;
  EXPECT_GT(want, 0u);
  EXPECT_EQ(out["seek"]["messages"], want);
  EXPECT_EQ(out["seek"]["outside"], 0);
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapCoreIndexed, ::testing::Values("zstd", "lz4", "none"));

TEST(McapCoreReaderTruncated, ReadsTheSameReadablePrefixAsOurReader) {
  const std::string why = ensure_mcap_core();
  if (!why.empty()) GTEST_SKIP() << why;
  const std::string path = rtest::temp_path("core_full.mcap");
  record(path, "png", 6);
  const std::string bytes = rtest::slurp(path);
  for (double frac : {0.3, 0.6, 0.95}) {
    const std::string cut = rtest::temp_path("core_cut.mcap");
    rtest::spit(cut, bytes.substr(0, static_cast<size_t>(bytes.size() * frac)));
    const tether::record::McapReader ours(cut);
    const json out = check_with_mcap_core(cut);
    EXPECT_FALSE(out["done"].get<bool>());
    EXPECT_EQ(out["total"], ours.messages().size()) << "cut at " << frac;
  }
}

TEST(McapCoreWriter, OurReaderAndPlayerReadItsChunkedLogs) {
  const std::string why = ensure_mcap_core();
  if (!why.empty()) GTEST_SKIP() << why;
  const std::string path = rtest::temp_path("written_by_mcap_core.mcap");
  const std::string schema = std::string(TETHER_SOURCE_DIR) + "/framework/msgs/schemas/tether/Target.json";
  const Shell s = sh("NODE_PATH='" + kNpmDir + "/node_modules' node '" + std::string(TETHER_SOURCE_DIR) +
                     "/tests/record/mcap_core_write.js' '" + path + "' '" + schema + "'");
  ASSERT_EQ(s.status, 0) << s.out;
  const tether::record::McapReader ours(path);
  EXPECT_TRUE(ours.status().complete) << ours.status().problem;
  EXPECT_EQ(ours.library(), "@mcap/core test");
  ASSERT_EQ(ours.messages().size(), 50u);
  // No tether_type metadata: the player types the channel by its schema name.
  rtest::received().clear();
  std::string err;
  ASSERT_TRUE(rtest::run_graph_yaml("nodes:\n  play: {plugin: mcap_player, params: {path: '" + path +
                                        "', rate: 0}}\n  col: {plugin: rt_collect}\nedges:\n"
                                        "  - play.target -> col.target\n",
                                    true, &err))
      << err;
  const auto& got = rtest::received()["col"];
  ASSERT_EQ(got.size(), 50u);
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].stamp_ns, 1'000'000'000 + static_cast<int64_t>(i) * 40'000'000);
    const auto t = got[i].packet.as<tether::Target>();
    EXPECT_EQ(t->present, i % 7 != 3);
    EXPECT_EQ(t->center.x, 100 + i * 0.5);
  }
}

TEST(FoxgloveSchemas, ShippedCopiesAreTheNpmPackagesSchemas) {
  const std::string why = ensure_mcap_core();
  if (!why.empty()) GTEST_SKIP() << why;
  for (const char* name : {"CompressedImage", "RawImage", "Odometry"}) {
    const Shell s = sh("NODE_PATH='" + kNpmDir + "/node_modules' node -e 'process.stdout.write("
                       "JSON.stringify(require(\"@foxglove/schemas/jsonschema\")." + std::string(name) +
                       ", null, 2) + \"\\n\")'");
    ASSERT_EQ(s.status, 0) << s.out;
    EXPECT_EQ(s.out, rtest::slurp(std::string(TETHER_SOURCE_DIR) + "/framework/msgs/schemas/foxglove/" +
                                  name + ".json"))
        << name << " differs from @foxglove/schemas 2.1.0; run framework/msgs/schemas/foxglove/update.sh";
  }
}
