// The live view against a client nobody here wrote: @foxglove/ws-protocol's FoxgloveClient
// (foxglove_client_check.js) on a running `tether run --live` graph (live_test_graph.yaml).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>

#include "live_process.hpp"

using nlohmann::json;
using live_test::TetherProcess;

namespace {

const std::string kGraph = "tests/live/live_test_graph.yaml";

// The script's report: its last line.
json report_of(const tether_test::Shell& s) {
  std::string text = s.out;
  while (!text.empty() && text.back() == '\n') text.pop_back();
  const size_t nl = text.rfind('\n');
  try {
    return json::parse(nl == std::string::npos ? text : text.substr(nl + 1));
  } catch (const json::exception&) {
    ADD_FAILURE() << "no JSON report from the client:\n" << s.out;
    return json{{"errors", {"no report"}}};
  }
}

class LiveProtocol : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string why = live_test::missing_tool(false);
    if (!why.empty()) GTEST_SKIP() << why;
    const std::string npm = live_test::npm_ready();
    ASSERT_EQ(npm, "");
  }
};

}  // namespace

TEST_F(LiveProtocol, FoxgloveClientSeesChannelsMessagesAndParameters) {
  TetherProcess tether(kGraph + " --live 0");
  ASSERT_FALSE(tether.url().empty()) << tether.log();
  const json r = report_of(live_test::node("foxglove_client_check.js", tether.ws_url()));
  ASSERT_TRUE(r["errors"].empty()) << r.dump(2) << "\n" << tether.log();

  EXPECT_EQ(r["subprotocol"], "foxglove.websocket.v1");
  for (const char* cap : {"parameters", "parametersSubscribe", "time"})
    EXPECT_NE(std::find(r["serverInfo"]["capabilities"].begin(), r["serverInfo"]["capabilities"].end(),
                        cap),
              r["serverInfo"]["capabilities"].end())
        << cap;

  // Every recordable output as /NODE/PORT, with the recorder's schemas; the statistics channel.
  std::map<std::string, std::string> schema;
  for (const auto& c : r["channels"]) {
    schema[c["topic"]] = c["schemaName"];
    EXPECT_EQ(c["encoding"], "json");
    EXPECT_EQ(c["schemaEncoding"], "jsonschema");
  }
  EXPECT_EQ(schema["/frames/image"], "foxglove.CompressedImage");
  EXPECT_EQ(schema["/frames/truth"], "tether.GroundTruth");
  EXPECT_EQ(schema["/det/target"], "tether.Target");
  EXPECT_EQ(schema["/kf/target"], "tether.Target");
  EXPECT_EQ(schema["/kf/window"], "tether.Window");
  EXPECT_EQ(schema["/kf/estimate"], "tether.StateEstimate");
  EXPECT_EQ(schema["/head/command"], "tether.PanTiltCommand");
  EXPECT_EQ(schema["/tether/stats"], "tether.LiveStats");
  EXPECT_EQ(schema.count("/head_sink/in"), 0u);  // inputs are no channels

  // Messages decoded and checked against the advertised schemas; stamps in the binary header.
  for (const char* t : {"/frames/image", "/kf/target", "/kf/window", "/head/command", "/tether/stats"})
    EXPECT_GE(r["received"][t].get<int>(), 3) << t;
  EXPECT_TRUE(r["schemaErrors"].empty()) << r["schemaErrors"].dump(2);
  EXPECT_TRUE(r["stampsMatch"]);
  EXPECT_TRUE(r["increasing:/frames/image"]);
  EXPECT_EQ(r["image"]["format"], "jpeg");
  EXPECT_TRUE(r["image"]["jpeg"]);
  EXPECT_GT(r["image"]["bytes"].get<int>(), 1000);
  EXPECT_TRUE(r["target"]["present"]);
  EXPECT_GT(r["target"]["box"]["width"].get<double>(), 10);
  EXPECT_EQ(r["stats"]["nodes"], json({"frames", "det", "kf", "head", "head_sink", "target_sink"}));
  EXPECT_EQ(r["stats"]["edges"], 7);
  EXPECT_NEAR(r["stats"]["frames_rate_hz"].get<double>(), 15, 4);
  EXPECT_GT(r["stats"]["det_mean_us"].get<double>(), 0);
  EXPECT_EQ(r["stats"]["live"]["clients"].size(), 1u);
  EXPECT_GT(r["timeMessages"].get<int>(), 0);

  // Parameters as NODE.PARAM; doubles typed float64.
  EXPECT_GT(r["paramCount"].get<int>(), 30);
  EXPECT_EQ(r["windowScaleBefore"], 2.0);
  EXPECT_EQ(r["windowScaleType"], "float64");
  EXPECT_EQ(r["kfQ"], json({2000.0, 2000.0}));
  EXPECT_EQ(r["framesWidth"], 320);

  // A dynamic change: answered, heard by the parameter subscription, read back.
  EXPECT_EQ(r["setReply"][0]["value"], 3.5);
  EXPECT_EQ(r["updateValue"], 3.5);
  EXPECT_EQ(r["readback"], json({3.5}));

  // Refused values: the graph file's error texts as error status messages; the old value stays.
  const json& no = r["refusals"];
  EXPECT_EQ(no["range"]["message"], "node 'kf': parameter 'window_scale' value 50 is out of range [1, 20]");
  EXPECT_EQ(no["range"]["reply"][0]["value"], 3.5);
  EXPECT_NE(no["static"]["message"].get<std::string>().find("cannot change while the graph runs"),
            std::string::npos);
  EXPECT_EQ(no["static"]["reply"][0]["value"], 320);
  EXPECT_EQ(no["unknownNode"]["message"], "no node named 'nosuch' in the graph");
  EXPECT_NE(no["unknownParam"]["message"].get<std::string>().find("did you mean 'window_scale'"),
            std::string::npos);
  EXPECT_NE(no["badName"]["message"].get<std::string>().find("NODE.PARAM"), std::string::npos);
  EXPECT_EQ(no["wrongType"]["message"],
            "node 'kf': parameter 'max_misses' expects int (a whole number), got 'many'");
  EXPECT_EQ(r["windowScaleAfterRefusal"], 3.5);

  // Bad input gets status messages, the connection stays; unsubscribe stops; reconnect works.
  EXPECT_GE(r["badInputStatuses"].get<int>(), 3);
  EXPECT_EQ(r["afterUnsubscribe"], 0);
  EXPECT_TRUE(r["sameSession"]);
  EXPECT_TRUE(r["receivedAfterReconnect"]);

  EXPECT_EQ(tether.stop(), 130) << tether.log();  // SIGINT: stopped, exit code 130
}

// Eight readers keep the full frame rate while a ninth stops reading (its frames are dropped,
// counted, and the server's memory stays flat) and six more vanish: three right after
// subscribing, three in the middle of a frame they send. Large frames (1280x960 JPEG) fill the
// stalled client's socket buffers within seconds.
TEST_F(LiveProtocol, ManyClientsAStalledOneAndVanishingOnes) {
  TetherProcess tether(kGraph + " --live 0 --set frames.width=1280 --set frames.height=960");
  ASSERT_FALSE(tether.url().empty()) << tether.log();
  const json r = report_of(live_test::node(
      "foxglove_clients_check.js", tether.ws_url() + " 8 12 " + std::to_string(tether.pid())));
  ASSERT_TRUE(r["errors"].empty()) << r.dump(2) << "\n" << tether.log();
  ASSERT_EQ(r["reader_hz"].size(), 8u);
  for (const auto& hz : r["reader_hz"]) EXPECT_NEAR(hz.get<double>(), 15, 2.5) << r.dump(2);
  EXPECT_NEAR(r["frames_rate_hz"].get<double>(), 15, 2.5);
  EXPECT_EQ(r["clients_seen"], 9) << r.dump(2);  // the vanished ones are gone
  EXPECT_GT(r["stalled"]["dropped"].get<int>(), 0) << r.dump(2);
  EXPECT_LE(r["stalled"]["queued"].get<int>(), 32);
  for (const auto& d : r["readers_dropped"]) EXPECT_EQ(d, 0) << r.dump(2);
  // Memory: flat once the stalled client's buffers are full (first sample: 1.5 s in).
  const auto& rss = r["rss_mb"];
  EXPECT_LT(rss.back().get<double>() - rss[3].get<double>(), 20) << rss.dump();
  EXPECT_EQ(tether.stop(), 130) << tether.log();
}

// A token set with --live-token guards the page, the API and the WebSocket alike.
TEST_F(LiveProtocol, TokenIsRequiredWhenSet) {
  TetherProcess tether(kGraph + " --live 0 --live-token s3cret");
  ASSERT_FALSE(tether.url().empty()) << tether.log();
  EXPECT_NE(tether.url().find("?token=s3cret"), std::string::npos);
  const std::string base = "http://127.0.0.1:" + std::to_string(tether.port()) + "/";
  const json r = report_of(live_test::node("token_check.js", base + " s3cret"));
  ASSERT_TRUE(r["errors"].empty()) << r.dump(2);
  EXPECT_EQ(r["pageWithout"], 401);
  EXPECT_EQ(r["pageWrong"], 401);
  EXPECT_EQ(r["pageWith"], 200);
  EXPECT_EQ(r["apiWithout"], 401);
  EXPECT_EQ(r["wsWithout"], 401);
  EXPECT_EQ(r["wsWrong"], 401);
  EXPECT_EQ(r["wsWith"], "open tether");
  EXPECT_EQ(r["wsNoProtocol"], 400);
  EXPECT_EQ(tether.stop(), 130);
}

// Bad --live values are refused before anything runs; a port in use is an error naming it.
TEST_F(LiveProtocol, BadAddressesAreClearErrors) {
  const auto bad = tether_test::sh(std::string(TETHER_BINARY_DIR) + "/bin/tether run " + kGraph +
                                   " --live 127.0.0.1:notaport");
  EXPECT_EQ(WEXITSTATUS(bad.status), 2) << bad.out;
  EXPECT_NE(bad.out.find("expected [ADDRESS:]PORT"), std::string::npos) << bad.out;
  const auto host = tether_test::sh(std::string(TETHER_BINARY_DIR) + "/bin/tether run " + kGraph +
                                    " --live robot.local:8765");
  EXPECT_EQ(WEXITSTATUS(host.status), 1) << host.out;
  EXPECT_NE(host.out.find("is not an IP address"), std::string::npos) << host.out;
  TetherProcess first(kGraph + " --live 0");
  ASSERT_FALSE(first.url().empty());
  const auto taken = tether_test::sh(std::string(TETHER_BINARY_DIR) + "/bin/tether run " + kGraph +
                                     " --live " + std::to_string(first.port()));
  EXPECT_EQ(WEXITSTATUS(taken.status), 1) << taken.out;
  EXPECT_NE(taken.out.find("cannot listen on 127.0.0.1:" + std::to_string(first.port())),
            std::string::npos)
      << taken.out;
}

// A graph that chooses its streams: foxglove_server serves what is wired to it.
TEST_F(LiveProtocol, FoxgloveServerNodeServesItsInputs) {
  TetherProcess tether("tests/live/fox_node_graph.yaml");
  ASSERT_FALSE(tether.url().empty()) << tether.log();
  const json r = report_of(live_test::node("fox_node_check.js", tether.ws_url()));
  ASSERT_TRUE(r["errors"].empty()) << r.dump(2);
  EXPECT_EQ(r["channels"], json({{"/camera", "foxglove.CompressedImage"}, {"/truth", "tether.GroundTruth"}}));
  EXPECT_GE(r["received"]["/camera"].get<int>(), 5);
  EXPECT_GE(r["received"]["/truth"].get<int>(), 5);
  EXPECT_EQ(r["format"], "jpeg");
  EXPECT_TRUE(r["capabilities"].empty());
  EXPECT_NE(r["status"].get<std::string>().find("no parameters"), std::string::npos) << r.dump(2);
  EXPECT_EQ(tether.stop(), 130) << tether.log();
}
