// mcap_recorder and mcap_player in graphs: every message back bit-exact, deterministic
// replays, pacing, and clear errors for bad parameters, types and logs.
#include <gtest/gtest.h>

#include <chrono>

#include "mcap_format.hpp"
#include "mcap_reader.hpp"
#include "record_test_nodes.hpp"
#include "test_files.hpp"

using namespace tether::record;

namespace {

const char* kTopics =
    "/camera,/depth,/target,/window,/estimate,/velocity,/pantilt,/odometry,/truth";

std::string recorder_graph(const std::string& path, const std::string& format) {
  std::string y = "nodes:\n  src: {plugin: rt_script_source}\n  rec: {plugin: mcap_recorder, params: {path: '" +
                  path + "', image_format: " + format + ", topics: '" + kTopics + "'}}\nedges:\n";
  for (int p = 0; p < rtest::kPorts; ++p)
    y += std::string("  - src.") + rtest::port_name(p) + " -> rec.in" + std::to_string(p) + "\n";
  return y;
}

std::string player_graph(const std::string& path, const std::string& extra_params = "rate: 0") {
  std::string y = "nodes:\n  play: {plugin: mcap_player, params: {path: '" + path + "', " +
                  extra_params + "}}\n  col: {plugin: rt_collect}\nedges:\n";
  for (int p = 0; p < rtest::kPorts; ++p)
    y += std::string("  - play.") + rtest::port_name(p) + " -> col." + rtest::port_name(p) + "\n";
  return y;
}

// Records the script to `path` in a deterministic run.
void record(const std::vector<rtest::Scripted>& script, const std::string& path,
            const std::string& format = "png") {
  rtest::script() = script;
  rtest::fail_after() = -1;
  std::string err;
  ASSERT_TRUE(rtest::run_graph_yaml(recorder_graph(path, format), true, &err)) << err;
}

std::vector<rtest::Received> replay(const std::string& path, const std::string& params = "rate: 0",
                                    bool deterministic = true) {
  rtest::received().clear();
  std::string err;
  EXPECT_TRUE(rtest::run_graph_yaml(player_graph(path, params), deterministic, &err)) << err;
  return rtest::received()["col"];
}

}  // namespace

TEST(RecorderPlayer, EveryMessageComesBackBitExactWithItsStamp) {
  const std::string path = rtest::temp_path("roundtrip.mcap");
  const auto script = rtest::make_script(12);
  record(script, path);

  McapReader log(path);
  ASSERT_TRUE(log.status().complete) << log.status().problem;
  EXPECT_EQ(log.messages().size(), script.size());
  EXPECT_EQ(log.channels().size(), static_cast<size_t>(rtest::kPorts));
  EXPECT_EQ(log.schema_of(*log.find_topic("/camera"))->name, "foxglove.CompressedImage");
  EXPECT_EQ(log.schema_of(*log.find_topic("/depth"))->name, "foxglove.RawImage");
  EXPECT_EQ(log.schema_of(*log.find_topic("/odometry"))->name, "foxglove.Odometry");
  EXPECT_EQ(log.schema_of(*log.find_topic("/target"))->name, "tether.Target");
  EXPECT_EQ(log.find_topic("/estimate")->metadata.at("tether_type"), "StateEstimate");

  const auto got = replay(path);
  ASSERT_EQ(got.size(), script.size());
  // Per port, the same messages in the same order, with the same stamps.
  for (int p = 0; p < rtest::kPorts; ++p) {
    std::vector<const rtest::Scripted*> want;
    std::vector<const rtest::Received*> have;
    for (const auto& s : script)
      if (s.port == p) want.push_back(&s);
    for (const auto& r : got)
      if (r.port == p) have.push_back(&r);
    ASSERT_EQ(have.size(), want.size()) << rtest::port_name(p);
    for (size_t i = 0; i < want.size(); ++i) {
      EXPECT_EQ(have[i]->stamp_ns, want[i]->stamp_ns) << rtest::port_name(p) << " #" << i;
      EXPECT_TRUE(rtest::same_packet(have[i]->packet, want[i]->packet))
          << rtest::port_name(p) << " #" << i;
    }
  }
}

TEST(RecorderPlayer, DeterministicReplaysAreIdentical) {
  const std::string path = rtest::temp_path("det.mcap");
  record(rtest::make_script(6), path, "jpeg");
  const auto a = replay(path);
  const auto b = replay(path, "rate: 1");  // pacing is off in deterministic runs
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].stamp_ns, b[i].stamp_ns);
    EXPECT_EQ(a[i].port, b[i].port);
    EXPECT_EQ(a[i].packet.seq, b[i].packet.seq);
    EXPECT_TRUE(rtest::same_packet(a[i].packet, b[i].packet)) << "#" << i;
  }
  // Stamps never go backwards on replay.
  for (size_t i = 1; i < a.size(); ++i) EXPECT_LE(a[i - 1].stamp_ns, a[i].stamp_ns);
}

TEST(RecorderPlayer, RealTimeReplayKeepsTheRecordedPaceScaledByRate) {
  // 6 frames 80 ms apart: 0.4 s of log.
  const std::string path = rtest::temp_path("pace.mcap");
  std::vector<rtest::Scripted> targets;
  for (const auto& s : rtest::make_script(6, 1'000'000'000, 80'000'000))
    if (s.port == rtest::kTarget) targets.push_back(s);
  record(targets, path);
  auto wall = [&](const std::string& params) {
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(replay(path, params, false).size(), 6u);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  EXPECT_GE(wall("rate: 1"), 0.38);
  EXPECT_GE(wall("rate: 2"), 0.19);
  EXPECT_LT(wall("rate: 0"), wall("rate: 1"));
}

TEST(RecorderPlayer, TopicParamsChooseChannelsAndBadChoicesAreClearErrors) {
  const std::string path = rtest::temp_path("choose.mcap");
  record(rtest::make_script(3), path);
  // One port chosen: only that topic is replayed.
  auto only = replay(path, "rate: 0, velocity_topic: /velocity");
  ASSERT_EQ(only.size(), 3u);
  for (const auto& r : only) EXPECT_EQ(r.port, rtest::kVelocity);

  rtest::received().clear();
  std::string err;
  EXPECT_FALSE(rtest::run_graph_yaml(player_graph(path, "target_topic: /targte"), true, &err));
  EXPECT_NE(err.find("no topic '/targte'"), std::string::npos) << err;
  EXPECT_NE(err.find("did you mean '/target'"), std::string::npos) << err;

  EXPECT_FALSE(rtest::run_graph_yaml(player_graph(path, "target_topic: /velocity"), true, &err));
  EXPECT_NE(err.find("holds VelocityCommand"), std::string::npos) << err;
  EXPECT_NE(err.find("sends Target"), std::string::npos) << err;

  EXPECT_FALSE(rtest::run_graph_yaml(player_graph("/nonexistent/log.mcap"), true, &err));
  EXPECT_NE(err.find("/nonexistent/log.mcap"), std::string::npos) << err;
}

TEST(RecorderPlayer, TwoTopicsOfOneTypeMustBeChosen) {
  const std::string path = rtest::temp_path("two.mcap");
  std::vector<rtest::Scripted> s;
  for (const auto& m : rtest::make_script(3))
    if (m.port == rtest::kTarget) s.push_back(m);  // each goes to both recorder inputs
  rtest::script() = s;
  std::string yaml =
      "nodes:\n  src: {plugin: rt_script_source}\n  rec: {plugin: mcap_recorder, params: {path: '" +
      path + "', topics: '/measurement,/filtered'}}\nedges:\n  - src.target -> rec.in0\n  - src.target -> rec.in1\n";
  std::string err;
  ASSERT_TRUE(rtest::run_graph_yaml(yaml, true, &err)) << err;
  EXPECT_FALSE(rtest::run_graph_yaml(player_graph(path), true, &err));
  EXPECT_NE(err.find("choose one with param 'target_topic'"), std::string::npos) << err;
  EXPECT_EQ(replay(path, "rate: 0, target_topic: /filtered").size(), 3u);
}

TEST(Recorder, UnrecordableTypesAndBadParamsAreClearErrors) {
  std::string err;
  const std::string path = rtest::temp_path("ticks.mcap");
  EXPECT_FALSE(rtest::run_graph_yaml(
      "nodes:\n  t: {plugin: tick_source, params: {count: 3, rate_hz: 1000}}\n"
      "  rec: {plugin: mcap_recorder, params: {path: '" + path + "'}}\n"
      "edges:\n  - t.tick -> rec.in0\n", true, &err));
  EXPECT_NE(err.find("'Empty' cannot be recorded"), std::string::npos) << err;
  EXPECT_NE(err.find("in0"), std::string::npos) << err;
  // What was recorded before the failure is a complete log (stop() closed it).
  EXPECT_TRUE(McapReader(path).status().complete);

  EXPECT_FALSE(rtest::run_graph_yaml(
      "nodes:\n  src: {plugin: rt_script_source}\n  rec: {plugin: mcap_recorder, params: {path: '" +
      path + "', topics: '/a,/a'}}\nedges:\n  - src.target -> rec.in0\n", true, &err));
  EXPECT_NE(err.find("named twice"), std::string::npos) << err;

  // Missing folders are created; a folder that cannot be (a file is in the way) is an error.
  rtest::script() = rtest::make_script(1);
  const std::string nested = rtest::temp_path("new/folder/x.mcap");
  EXPECT_TRUE(rtest::run_graph_yaml(
      "nodes:\n  src: {plugin: rt_script_source}\n  rec: {plugin: mcap_recorder, params: {path: '" +
      nested + "'}}\nedges:\n  - src.target -> rec.in0\n", true, &err)) << err;
  EXPECT_TRUE(McapReader(nested).status().complete);
  const std::string blocked = rtest::temp_path("a_file");
  rtest::spit(blocked, "x");
  EXPECT_FALSE(rtest::run_graph_yaml(
      "nodes:\n  src: {plugin: rt_script_source}\n  rec: {plugin: mcap_recorder, params: {path: '" +
      blocked + "/x.mcap'}}\nedges:\n  - src.target -> rec.in0\n", true, &err));
  EXPECT_NE(err.find("cannot create log '" + blocked + "/x.mcap'"), std::string::npos) << err;
}

TEST(Recorder, ANodeFailureLeavesACompleteLogOfWhatCameBefore) {
  const std::string path = rtest::temp_path("failure.mcap");
  const auto script = rtest::make_script(6);
  rtest::script() = script;
  rtest::fail_after() = 20;
  std::string err;
  EXPECT_FALSE(rtest::run_graph_yaml(recorder_graph(path, "png"), true, &err));
  rtest::fail_after() = -1;
  EXPECT_NE(err.find("scripted failure"), std::string::npos) << err;
  McapReader log(path);
  EXPECT_TRUE(log.status().complete) << log.status().problem;
  ASSERT_GT(log.messages().size(), 0u);
  EXPECT_LE(log.messages().size(), 20u);
}

TEST(Player, ATruncatedLogReplaysItsReadablePart) {
  const std::string path = rtest::temp_path("full.mcap");
  const auto script = rtest::make_script(8);
  record(script, path);
  const std::string bytes = rtest::slurp(path);
  const std::string cut = rtest::temp_path("half.mcap");
  rtest::spit(cut, bytes.substr(0, bytes.size() / 2));
  McapReader log(cut);
  ASSERT_FALSE(log.status().complete);
  const auto got = replay(cut);
  EXPECT_GT(got.size(), 0u);
  EXPECT_EQ(got.size(), log.messages().size());
  EXPECT_LT(got.size(), script.size());
}

namespace {

// The byte offset of a digit inside a Target message's payload in the middle of the log, to
// change into another digit: the message still decodes, only the CRC tells.
uint64_t digit_in_a_middle_target(const McapReader& log) {
  const McapChannel* c = log.find_topic("/target");
  EXPECT_NE(c, nullptr);
  const auto refs = log.messages_of(*c);
  const McapMessageRef& m = refs.at(refs.size() / 2);
  const std::string data = log.read_data(m);
  const size_t at = data.find_first_of("123456789", data.find("\"center\""));
  EXPECT_NE(at, std::string::npos) << data;
  return m.data_offset + at;
}

// The recorded log's messages rewritten as another writer would: in chunks of `per_chunk`
// messages, each chunk with its CRC, no data section CRC.
std::string chunked_copy(const std::string& path, size_t per_chunk) {
  using namespace tether::record::mcap;
  McapReader log(path);
  std::string defs;
  for (const auto& [id, sc] : log.schemas()) {
    RecordBuilder b;
    b.u16(sc.id);
    b.str(sc.name);
    b.str(sc.encoding);
    b.str(sc.data);
    defs += b.record(kSchema);
  }
  for (const auto& [id, ch] : log.channels()) {
    RecordBuilder b;
    b.u16(ch.id);
    b.u16(ch.schema_id);
    b.str(ch.topic);
    b.str(ch.message_encoding);
    b.string_map(ch.metadata);
    defs += b.record(kChannel);
  }
  const std::string magic(reinterpret_cast<const char*>(kMagic), kMagicSize);
  RecordBuilder header;
  header.str("");
  header.str("chunked copy");
  std::string out = magic + header.record(kHeader);
  const auto& msgs = log.messages();
  for (size_t first = 0; first < msgs.size(); first += per_chunk) {
    std::string records = first == 0 ? defs : "";
    const size_t last = std::min(msgs.size(), first + per_chunk);
    for (size_t i = first; i < last; ++i) {
      RecordBuilder m;
      m.u16(msgs[i].channel_id);
      m.u32(msgs[i].sequence);
      m.u64(msgs[i].log_time);
      m.u64(msgs[i].publish_time);
      const std::string data = log.read_data(msgs[i]);
      m.bytes(data.data(), data.size());
      records += m.record(kMessage);
    }
    RecordBuilder chunk;
    chunk.u64(msgs[first].log_time);
    chunk.u64(msgs[last - 1].log_time);
    chunk.u64(records.size());
    chunk.u32(crc32_update(0, records.data(), records.size()));
    chunk.str("");
    chunk.u64(records.size());
    chunk.bytes(records.data(), records.size());
    out += chunk.record(kChunk);
  }
  RecordBuilder end, footer;
  end.u32(0);
  footer.u64(0);
  footer.u64(0);
  footer.u32(0);
  return out + end.record(kDataEnd) + footer.record(kFooter) + magic;
}

}  // namespace

// Issue 8, defect 7: the player said "replaying the readable part" of a log whose data CRC did
// not match, then replayed every message, the damaged one too.
TEST(Player, ADamagedUnchunkedLogIsRefusedUnlessUnverifiedMessagesAreAskedFor) {
  const std::string path = rtest::temp_path("good.mcap");
  record(rtest::make_script(8), path, "png, flush: true");  // unchunked: one data CRC only
  std::string bytes = rtest::slurp(path);
  McapReader good(path);
  const uint64_t at = digit_in_a_middle_target(good);
  bytes[at] = bytes[at] == '9' ? '8' : static_cast<char>(bytes[at] + 1);
  const std::string damaged = rtest::temp_path("damaged.mcap");
  rtest::spit(damaged, bytes);
  McapReader log(damaged);
  ASSERT_TRUE(log.status().damaged) << log.status().problem;
  ASSERT_EQ(log.status().intact_messages, 0u);
  ASSERT_EQ(log.messages().size(), good.messages().size());

  rtest::received().clear();
  std::string err;
  EXPECT_FALSE(rtest::run_graph_yaml(player_graph(damaged), true, &err));
  EXPECT_NE(err.find("damaged log"), std::string::npos) << err;
  EXPECT_NE(err.find("not replaying it"), std::string::npos) << err;
  EXPECT_NE(err.find("replay_unverified: true"), std::string::npos) << err;
  EXPECT_TRUE(rtest::received()["col"].empty());

  // Asked for, every message read goes out (one of them changed).
  const auto all = replay(damaged, "rate: 0, replay_unverified: true");
  EXPECT_EQ(all.size(), replay(path).size());
}

TEST(Player, ADamagedChunkedLogReplaysOnlyTheChunksBeforeTheDamage) {
  const std::string path = rtest::temp_path("flat.mcap");
  record(rtest::make_script(8), path, "png, flush: true");  // unchunked, chunked below
  const size_t per_chunk = 10;
  std::string bytes = chunked_copy(path, per_chunk);
  const std::string chunked = rtest::temp_path("chunked.mcap");
  rtest::spit(chunked, bytes);
  McapReader intact(chunked);
  ASSERT_FALSE(intact.status().damaged) << intact.status().problem;
  const size_t total = intact.messages().size();
  ASSERT_GT(total, 3 * per_chunk);
  EXPECT_EQ(replay(chunked).size(), total);

  // A byte inside the third chunk's records: its CRC no longer matches.
  const McapMessageRef& victim = intact.messages()[2 * per_chunk + 3];
  ASSERT_GE(victim.chunk_buffer, -1);
  const size_t at = bytes.find(intact.read_data(victim));
  ASSERT_NE(at, std::string::npos);
  bytes[at + 1] ^= 0x01;
  const std::string damaged = rtest::temp_path("chunked_damaged.mcap");
  rtest::spit(damaged, bytes);
  McapReader log(damaged);
  ASSERT_TRUE(log.status().damaged) << log.status().problem;
  ASSERT_EQ(log.status().intact_messages, 2 * per_chunk);

  const auto got = replay(damaged);
  EXPECT_EQ(got.size(), 2 * per_chunk);
  // Every message that went out is one of the two intact chunks', none of the later ones.
  uint64_t last_intact = 0;
  for (size_t i = 0; i < 2 * per_chunk; ++i)
    last_intact = std::max(last_intact, intact.messages()[i].log_time);
  for (const auto& r : got) EXPECT_LE(static_cast<uint64_t>(r.stamp_ns), last_intact);
  // The reader stops at the damaged chunk: asking for unverified messages adds none here.
  EXPECT_EQ(replay(damaged, "rate: 0, replay_unverified: true").size(), log.messages().size());
}
