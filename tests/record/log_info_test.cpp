// `tether log info`: channels, counts and time range of a log; a truncated or foreign file
// gives its readable part and a clear error (exit 2).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "mcap_writer.hpp"
#include "packet_codec.hpp"
#include "test_files.hpp"

using namespace tether::record;

namespace {

struct Cli {
  int code;
  std::string out;
};
Cli tether_cli(const std::string& args) {
  const std::string cmd = std::string(TETHER_BINARY_DIR) + "/bin/tether " + args + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> p(::popen(cmd.c_str(), "r"), ::pclose);
  Cli r{-1, ""};
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p.get())) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(p.release());
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// 30 Targets at 10 Hz from t = 2 s, and 6 velocity commands at 2 Hz from t = 2.5 s.
std::string write_log() {
  const std::string path = rtest::temp_path("info.mcap");
  McapWriter w(path);
  const ChannelEncoding t = channel_encoding("Target", {});
  const ChannelEncoding v = channel_encoding("VelocityCommand", {});
  const uint16_t ct = w.add_channel(w.add_schema(t.schema_name, t.schema_encoding, t.schema_text),
                                    "/measurement", "json", {{"tether_type", "Target"}});
  const uint16_t cv = w.add_channel(w.add_schema(v.schema_name, v.schema_encoding, v.schema_text),
                                    "/cmd", "json", {{"tether_type", "VelocityCommand"}});
  for (int i = 0; i < 30; ++i) {
    const int64_t s = 2'000'000'000 + i * 100'000'000LL;
    w.write_message(ct, i, s, s, encode_packet(tether::Packet::of<tether::Target>(std::make_shared<const tether::Target>(), s), {}));
    if (i % 5 == 0) {
      const int64_t sv = s + 500'000'000;
      w.write_message(cv, i / 5, sv, sv, encode_packet(tether::Packet::of<tether::VelocityCommand>(std::make_shared<const tether::VelocityCommand>(), sv), {}));
    }
  }
  return path;
}

}  // namespace

TEST(LogInfo, ListsChannelsCountsAndTimeRange) {
  const std::string path = write_log();
  const Cli r = tether_cli("log info --check " + path);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("messages:  36"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2.000000000 .. 5.000000000 s (3.000 s)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("complete, data CRC ok, summary CRC ok"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/measurement"), std::string::npos);
  EXPECT_NE(r.out.find("tether.VelocityCommand"), std::string::npos);

  const Cli j = tether_cli("log info --json " + path);
  EXPECT_EQ(j.code, 0) << j.out;
  const auto info = nlohmann::json::parse(j.out);
  EXPECT_EQ(info["messages"], 36);
  EXPECT_EQ(info["complete"], true);
  EXPECT_EQ(info["start_ns"], 2'000'000'000);
  EXPECT_EQ(info["end_ns"], 5'000'000'000LL);
  ASSERT_EQ(info["channels"].size(), 2u);
  EXPECT_EQ(info["channels"][0]["topic"], "/measurement");
  EXPECT_EQ(info["channels"][0]["schema"], "tether.Target");
  EXPECT_EQ(info["channels"][0]["message_encoding"], "json");
  EXPECT_EQ(info["channels"][0]["messages"], 30);
  EXPECT_EQ(info["channels"][1]["messages"], 6);
}

TEST(LogInfo, TruncatedLogShowsTheReadablePartAndFails) {
  const std::string bytes = rtest::slurp(write_log());
  const std::string cut = rtest::temp_path("info_cut.mcap");
  rtest::spit(cut, bytes.substr(0, bytes.size() * 2 / 3));
  const Cli r = tether_cli("log info " + cut);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("TRUNCATED"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("error: '" + cut + "': truncated log: read "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/measurement"), std::string::npos) << r.out;
}

TEST(LogInfo, NonMcapAndMissingFilesAreClearErrors) {
  const std::string csv = rtest::temp_path("track.csv");
  rtest::spit(csv, "track,t,x,y\n1,0,1,2\n");
  Cli r = tether_cli("log info " + csv);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("is not an MCAP log"), std::string::npos) << r.out;
  r = tether_cli("log info /nonexistent.mcap");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("cannot open log '/nonexistent.mcap'"), std::string::npos) << r.out;
}
