// Chunked, indexed MCAP from McapWriter (the recorder's default): what is on disk (chunks,
// message indexes, chunk indexes, statistics, metadata indexes, summary offsets, CRCs), read
// back in each compression, cut at every chunk boundary; and rosbag2 bags from BagWriter
// (metadata.yaml, the rosbag2 Metadata record, QoS text, finding a bag's files).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>

#include "mcap_format.hpp"
#include "mcap_reader.hpp"
#include "mcap_writer.hpp"
#include "rosbag2.hpp"
#include "test_files.hpp"

using namespace tether::record;
using rtest::slurp;
using rtest::spit;
using rtest::temp_path;
namespace fs = std::filesystem;

namespace {

struct Record {
  uint8_t op;
  uint64_t offset;  // of the opcode
  std::string body;
};

// Every record of a complete file in order, top level only (chunks stay whole).
std::vector<Record> records(const std::string& bytes) {
  std::vector<Record> out;
  size_t pos = mcap::kMagicSize;
  while (pos + mcap::kRecordPrefix <= bytes.size() - mcap::kMagicSize) {
    mcap::FieldReader p(bytes.data() + pos, mcap::kRecordPrefix);
    const uint8_t op = p.u8("op");
    const uint64_t len = p.u64("len");
    out.push_back({op, pos, bytes.substr(pos + mcap::kRecordPrefix, len)});
    pos += mcap::kRecordPrefix + len;
  }
  return out;
}

// 3 channels, 600 messages of 100..400 bytes at 1 ms steps: several 16 KiB chunks.
McapWriterOptions chunked(const std::string& compression) {
  McapWriterOptions o;
  o.compression = compression;
  o.chunk_size = 16 * 1024;
  return o;
}

std::string payload(int i) { return std::string(100 + (i * 37) % 300, static_cast<char>('a' + i % 26)); }

void write_log(const std::string& path, const McapWriterOptions& o, int n = 600) {
  McapWriter w(path, o);
  const uint16_t s = w.add_schema("tether.Target", "jsonschema", "{}");
  const uint16_t c[3] = {w.add_channel(s, "/a", "json"), w.add_channel(s, "/b", "json"),
                         w.add_channel(0, "/c", "json")};
  for (int i = 0; i < n; ++i) {
    const uint64_t t = 1'000'000'000ULL + static_cast<uint64_t>(i) * 1'000'000ULL;
    w.write_message(c[i % 3], static_cast<uint32_t>(i), t, t, payload(i));
  }
  w.add_metadata("notes", {{"by", "test"}});
  w.close();
}

}  // namespace

class Chunked : public ::testing::TestWithParam<std::string> {};

TEST_P(Chunked, EveryMessageReadsBackAndTheFileIsIndexed) {
  const std::string path = temp_path("chunked_" + GetParam() + ".mcap");
  write_log(path, chunked(GetParam()));
  McapReader r(path);
  ASSERT_TRUE(r.status().complete) << r.status().problem;
  EXPECT_TRUE(r.status().data_crc_checked);
  EXPECT_TRUE(r.status().summary_crc_checked);
  ASSERT_EQ(r.messages().size(), 600u);
  for (size_t i = 0; i < 600; ++i) {
    EXPECT_EQ(r.messages()[i].sequence, i);
    ASSERT_EQ(r.read_data(r.messages()[i]), payload(static_cast<int>(i)));
  }
  ASSERT_EQ(r.chunk_compressions().size(), 1u);
  EXPECT_EQ(r.chunk_compressions().begin()->first, GetParam());
  const uint64_t chunks = r.chunk_compressions().begin()->second;
  EXPECT_GE(chunks, 5u);
  ASSERT_EQ(r.metadata().size(), 1u);
  EXPECT_EQ(r.metadata()[0].name, "notes");
  EXPECT_EQ(r.metadata()[0].entries.at("by"), "test");

  // The layout, record by record: no message outside a chunk; each chunk followed by one
  // MessageIndex per channel in it; the summary's ChunkIndexes point at the chunks and their
  // indexes, each index entry at a Message record inside the decompressed chunk; Statistics
  // count what was written; SummaryOffsets point at each group.
  const std::string bytes = slurp(path);
  const std::vector<Record> recs = records(bytes);
  std::map<uint64_t, const Record*> at;
  for (const Record& rec : recs) at[rec.offset] = &rec;
  size_t chunk_records = 0, index_records = 0, chunk_indexes = 0;
  bool summary = false;
  uint64_t indexed_messages = 0;
  std::map<uint8_t, std::pair<uint64_t, uint64_t>> groups;
  for (const Record& rec : recs) {
    if (rec.op == mcap::kDataEnd) summary = true;
    EXPECT_NE(rec.op, mcap::kMessage) << "a message outside a chunk at byte " << rec.offset;
    if (rec.op == mcap::kChunk) ++chunk_records;
    if (rec.op == mcap::kMessageIndex) ++index_records;
    if (rec.op == mcap::kSummaryOffset) {
      mcap::FieldReader f(rec.body.data(), rec.body.size());
      const uint8_t op = f.u8("op");
      const uint64_t start = f.u64("start");
      groups[op] = {start, f.u64("length")};
      ASSERT_TRUE(at.count(start));
      EXPECT_EQ(at[start]->op, op);
    }
    if (rec.op == mcap::kStatistics) {
      mcap::FieldReader f(rec.body.data(), rec.body.size());
      EXPECT_EQ(f.u64("messages"), 600u);
      EXPECT_EQ(f.u16("schemas"), 1u);
      EXPECT_EQ(f.u32("channels"), 3u);
      EXPECT_EQ(f.u32("attachments"), 0u);
      EXPECT_EQ(f.u32("metadata"), 1u);
      EXPECT_EQ(f.u32("chunks"), chunks);
      EXPECT_EQ(f.u64("start"), 1'000'000'000u);
      EXPECT_EQ(f.u64("end"), 1'000'000'000u + 599'000'000u);
    }
    if (rec.op != mcap::kChunkIndex) continue;
    ASSERT_TRUE(summary);
    ++chunk_indexes;
    mcap::FieldReader f(rec.body.data(), rec.body.size());
    const uint64_t start = f.u64("start"), end = f.u64("end");
    const uint64_t chunk_at = f.u64("chunk_start"), chunk_len = f.u64("chunk_length");
    const uint32_t offsets_len = f.u32("offsets");
    mcap::FieldReader offsets(f.take(offsets_len, "offsets"), offsets_len);
    const uint64_t index_len = f.u64("index_length");
    EXPECT_EQ(f.str("compression"), GetParam() == "none" ? "" : GetParam());
    const uint64_t compressed = f.u64("compressed"), uncompressed = f.u64("uncompressed");
    ASSERT_TRUE(at.count(chunk_at));
    const Record& chunk = *at[chunk_at];
    ASSERT_EQ(chunk.op, mcap::kChunk);
    EXPECT_EQ(chunk.body.size() + mcap::kRecordPrefix, chunk_len);
    mcap::FieldReader c(chunk.body.data(), chunk.body.size());
    EXPECT_EQ(c.u64("start"), start);
    EXPECT_EQ(c.u64("end"), end);
    EXPECT_EQ(c.u64("uncompressed"), uncompressed);
    c.u32("crc");
    c.str("compression");
    EXPECT_EQ(c.u64("records"), compressed);
    // The chunk's records, decompressed by the reader's own path: read every indexed message.
    uint64_t index_bytes = 0;
    while (offsets.remaining()) {
      offsets.u16("channel");
      const uint64_t mi_at = offsets.u64("offset");
      ASSERT_TRUE(at.count(mi_at));
      const Record& mi = *at[mi_at];
      ASSERT_EQ(mi.op, mcap::kMessageIndex);
      index_bytes += mi.body.size() + mcap::kRecordPrefix;
      EXPECT_GT(mi_at, chunk_at);
      mcap::FieldReader m(mi.body.data(), mi.body.size());
      m.u16("channel");
      const uint32_t n = m.u32("entries");
      for (uint32_t k = 0; k < n / 16; ++k) {
        const uint64_t t = m.u64("time");
        m.u64("offset");
        EXPECT_GE(t, start);
        EXPECT_LE(t, end);
        ++indexed_messages;
      }
    }
    EXPECT_EQ(index_bytes, index_len);
  }
  EXPECT_EQ(chunk_records, chunks);
  EXPECT_EQ(chunk_indexes, chunks);
  EXPECT_GE(index_records, chunks);
  EXPECT_EQ(indexed_messages, 600u);
  for (uint8_t op : {mcap::kSchema, mcap::kChannel, mcap::kStatistics, mcap::kChunkIndex,
                     mcap::kMetadataIndex})
    EXPECT_TRUE(groups.count(op)) << mcap::opcode_name(op) << " has no SummaryOffset";
}

TEST_P(Chunked, ACutFileReadsEveryFinishedChunk) {
  // What a kill leaves: the file up to any byte. Every chunk that is whole reads back, the
  // one cut through is left out, and the reader says the log was cut, not damaged.
  const std::string path = temp_path("cut_" + GetParam() + ".mcap");
  write_log(path, chunked(GetParam()), 300);
  const std::string bytes = slurp(path);
  std::vector<std::pair<uint64_t, uint64_t>> chunk_ends;  // (end offset, messages so far)
  {
    McapReader whole(path);
    ASSERT_TRUE(whole.status().complete);
  }
  uint64_t so_far = 0;
  for (const Record& rec : records(bytes)) {
    if (rec.op != mcap::kChunk) continue;
    mcap::FieldReader c(rec.body.data(), rec.body.size());
    const uint64_t start = c.u64("start"), end = c.u64("end");
    so_far += (end - start) / 1'000'000 + 1;  // one message per ms in this log
    chunk_ends.emplace_back(rec.offset + mcap::kRecordPrefix + rec.body.size(), so_far);
  }
  ASSERT_GE(chunk_ends.size(), 3u);
  const std::string cut = temp_path("cut_" + GetParam() + "_part.mcap");
  for (size_t k = 0; k < chunk_ends.size(); ++k) {
    const uint64_t end = chunk_ends[k].first;
    for (uint64_t n : {end - 1, end, end + 5}) {
      spit(cut, bytes.substr(0, n));
      McapReader r(cut);
      const uint64_t want = n >= end ? chunk_ends[k].second : k ? chunk_ends[k - 1].second : 0;
      EXPECT_EQ(r.messages().size(), want) << "cut at byte " << n;
      EXPECT_FALSE(r.status().complete);
      EXPECT_FALSE(r.status().damaged) << r.status().problem;
      for (size_t i = 0; i < r.messages().size(); ++i)
        ASSERT_EQ(r.read_data(r.messages()[i]), payload(static_cast<int>(i)));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Compressions, Chunked, ::testing::Values("none", "lz4", "zstd"));

TEST(ChunkedWriter, AChunkSpansAtMostItsDurationAndUnchunkedHasNoChunks) {
  const std::string path = temp_path("duration.mcap");
  McapWriterOptions o;
  o.chunk_duration_ns = 1'000'000'000;
  {
    McapWriter w(path, o);
    const uint16_t c = w.add_channel(0, "/slow", "json");
    for (int i = 0; i < 10; ++i) {  // 2 Hz: a chunk per second of log time, 3 messages each
      const uint64_t t = static_cast<uint64_t>(i) * 500'000'000ULL;
      w.write_message(c, i, t, t, "{}");
      EXPECT_EQ(w.messages_on_disk(), i >= 3 ? static_cast<uint64_t>(i / 3 * 3) : 0u) << i;
    }
    EXPECT_EQ(w.chunk_count(), 3u);
  }
  McapReader r(path);
  EXPECT_TRUE(r.status().complete);
  EXPECT_EQ(r.messages().size(), 10u);
  EXPECT_EQ(r.chunk_compressions().at("zstd"), 4u);

  const std::string flat = temp_path("flat.mcap");
  o.flush_each_message = true;
  {
    McapWriter w(flat, o);
    const uint16_t c = w.add_channel(0, "/x", "json");
    w.write_message(c, 0, 1, 1, "{}");
    EXPECT_EQ(w.messages_on_disk(), 1u);
  }
  McapReader u(flat);
  EXPECT_TRUE(u.status().complete);
  EXPECT_TRUE(u.chunk_compressions().empty());
  EXPECT_EQ(u.messages().size(), 1u);
}

TEST(ChunkedWriter, AnUnknownCompressionIsAClearError) {
  McapWriterOptions o;
  o.compression = "brotli";
  try {
    McapWriter w(temp_path("brotli.mcap"), o);
    FAIL() << "no error";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("compression 'brotli'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("zstd"), std::string::npos);
  }
}

// ---- rosbag2 ----------------------------------------------------------------------------

TEST(Rosbag2, QosTextIsTheYamlListRosbag2Reads) {
  const YAML::Node q = YAML::Load(rosbag2::offered_qos_profiles({}));
  ASSERT_TRUE(q.IsSequence());
  ASSERT_EQ(q.size(), 1u);
  EXPECT_EQ(q[0]["history"].as<int>(), 1);  // keep last
  EXPECT_EQ(q[0]["depth"].as<int>(), 10);
  EXPECT_EQ(q[0]["reliability"].as<int>(), 1);  // reliable
  EXPECT_EQ(q[0]["durability"].as<int>(), 2);   // volatile
  EXPECT_EQ(q[0]["deadline"]["sec"].as<int64_t>(), 9223372036LL);
  EXPECT_EQ(q[0]["liveliness_lease_duration"]["nsec"].as<int64_t>(), 854775807LL);
  EXPECT_FALSE(q[0]["avoid_ros_namespace_conventions"].as<bool>());
  const YAML::Node be = YAML::Load(rosbag2::offered_qos_profiles({false, true, 5}));
  EXPECT_EQ(be[0]["reliability"].as<int>(), 2);
  EXPECT_EQ(be[0]["durability"].as<int>(), 1);
  EXPECT_EQ(be[0]["depth"].as<int>(), 5);
}

TEST(Rosbag2, ABagFolderHasMetadataYamlWithEveryKeyAndItsMcapFile) {
  const std::string dir = (fs::path(temp_path("bags")) / "run1").string();
  const std::string def = "uint32 a\n";
  {
    rosbag2::BagWriter bag(dir, {});
    EXPECT_TRUE(bag.is_folder());
    EXPECT_EQ(bag.mcap_path(), (fs::path(dir) / "run1_0.mcap").string());
    const uint16_t c = bag.add_topic("/count", "std_msgs/msg/UInt32", def);
    for (uint32_t i = 0; i < 5; ++i)
      bag.write(c, i, 2'000'000'000ULL + i * 100'000'000ULL,
                std::string("\x00\x01\x00\x00", 4) + std::string(4, static_cast<char>(i)));
    bag.close();
  }
  const YAML::Node root = YAML::LoadFile((fs::path(dir) / "metadata.yaml").string());
  const YAML::Node m = root["rosbag2_bagfile_information"];
  ASSERT_TRUE(m.IsMap());
  EXPECT_EQ(m["version"].as<int>(), rosbag2::kMetadataVersion);
  EXPECT_EQ(m["storage_identifier"].as<std::string>(), "mcap");
  EXPECT_EQ(m["duration"]["nanoseconds"].as<uint64_t>(), 400'000'000u);
  EXPECT_EQ(m["starting_time"]["nanoseconds_since_epoch"].as<uint64_t>(), 2'000'000'000u);
  EXPECT_EQ(m["message_count"].as<uint64_t>(), 5u);
  ASSERT_EQ(m["topics_with_message_count"].size(), 1u);
  const YAML::Node t = m["topics_with_message_count"][0];
  EXPECT_EQ(t["message_count"].as<uint64_t>(), 5u);
  EXPECT_EQ(t["topic_metadata"]["name"].as<std::string>(), "/count");
  EXPECT_EQ(t["topic_metadata"]["type"].as<std::string>(), "std_msgs/msg/UInt32");
  EXPECT_EQ(t["topic_metadata"]["serialization_format"].as<std::string>(), "cdr");
  EXPECT_EQ(YAML::Load(t["topic_metadata"]["offered_qos_profiles"].as<std::string>())[0]["depth"]
                .as<int>(),
            10);
  EXPECT_TRUE(t["topic_metadata"]["type_description_hash"].IsScalar());
  EXPECT_EQ(m["compression_format"].as<std::string>(), "");
  EXPECT_EQ(m["compression_mode"].as<std::string>(), "");
  ASSERT_EQ(m["relative_file_paths"].size(), 1u);
  EXPECT_EQ(m["relative_file_paths"][0].as<std::string>(), "run1_0.mcap");
  ASSERT_EQ(m["files"].size(), 1u);
  EXPECT_EQ(m["files"][0]["path"].as<std::string>(), "run1_0.mcap");
  EXPECT_EQ(m["files"][0]["message_count"].as<uint64_t>(), 5u);
  EXPECT_EQ(m["files"][0]["duration"]["nanoseconds"].as<uint64_t>(), 400'000'000u);
  EXPECT_TRUE(m["custom_data"].IsMap());
  EXPECT_EQ(m["ros_distro"].as<std::string>(), "jazzy");

  // The MCAP file: profile ros2, ros2msg schema, cdr channel with its QoS, the rosbag2
  // Metadata record holding the same metadata.
  McapReader r((fs::path(dir) / "run1_0.mcap").string());
  ASSERT_TRUE(r.status().complete) << r.status().problem;
  EXPECT_EQ(r.profile(), "ros2");
  const McapChannel* c = r.find_topic("/count");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->message_encoding, "cdr");
  EXPECT_EQ(c->metadata.at("offered_qos_profiles"), rosbag2::offered_qos_profiles({}));
  EXPECT_EQ(r.schema_of(*c)->name, "std_msgs/msg/UInt32");
  EXPECT_EQ(r.schema_of(*c)->encoding, "ros2msg");
  EXPECT_EQ(r.schema_of(*c)->data, def);
  ASSERT_EQ(r.metadata().size(), 1u);
  EXPECT_EQ(r.metadata()[0].name, "rosbag2");
  EXPECT_EQ(r.metadata()[0].entries.at("ROS_DISTRO"), "jazzy");
  const rosbag2::BagInfo inside =
      rosbag2::parse_metadata_yaml(r.metadata()[0].entries.at("serialized_metadata"), "record");
  EXPECT_EQ(inside.message_count, 5u);
  EXPECT_EQ(inside.topics.at(0).name, "/count");

  // Finding the files again: through metadata.yaml, and without it.
  rosbag2::BagInfo info;
  bool has_meta = false;
  EXPECT_EQ(rosbag2::bag_files(dir, &info, &has_meta),
            std::vector<std::string>{(fs::path(dir) / "run1_0.mcap").string()});
  EXPECT_TRUE(has_meta);
  EXPECT_EQ(info.topics.at(0).message_count, 5u);
  fs::remove(fs::path(dir) / "metadata.yaml");
  EXPECT_EQ(rosbag2::bag_files(dir, nullptr, &has_meta).size(), 1u);
  EXPECT_FALSE(has_meta);
  const std::string empty = temp_path("empty_bag");
  fs::create_directories(empty);
  EXPECT_THROW(rosbag2::bag_files(empty), McapError);
}

TEST(Rosbag2, AnMcapPathIsOneFileWithoutMetadataYaml) {
  const std::string path = temp_path("single.mcap");
  EXPECT_FALSE(rosbag2::is_bag_folder_path(path));
  EXPECT_TRUE(rosbag2::is_bag_folder_path(temp_path("bagdir")));
  {
    rosbag2::BagWriter bag(path, {});
    EXPECT_FALSE(bag.is_folder());
    bag.add_topic("/x", "std_msgs/msg/UInt32", "uint32 data\n");
  }
  McapReader r(path);
  EXPECT_TRUE(r.status().complete);
  EXPECT_EQ(r.profile(), "ros2");
  EXPECT_FALSE(fs::exists(fs::path(path).parent_path() / "metadata.yaml"));
}

TEST(Rosbag2, BadMetadataYamlNamesTheFileAndTheKey) {
  try {
    rosbag2::parse_metadata_yaml("rosbag2_bagfile_information:\n  version: 8\n", "x/metadata.yaml");
    FAIL();
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("x/metadata.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("storage_identifier"), std::string::npos) << e.what();
  }
  EXPECT_THROW(rosbag2::parse_metadata_yaml("[1, 2", "y"), McapError);
}

TEST(Rosbag2, DefinitionsCompareByFieldsNotByComments) {
  const std::string ours =
      "std_msgs/Header header # the stamp\nuint32 height\n\n"
      "================================================================================\n"
      "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n";
  const std::string same =
      "# a comment\nstd_msgs/msg/Header   header\nuint32 height\n"
      "================================================================================\n"
      "MSG: std_msgs/msg/Header\nbuiltin_interfaces/msg/Time stamp\nstring frame_id # id\n";
  EXPECT_EQ(rosbag2::compare_definitions(same, ours, "sensor_msgs/msg/Image"), "");
  const std::string other = "std_msgs/Header header\nuint16 height\n";
  EXPECT_NE(rosbag2::compare_definitions(other, ours, "sensor_msgs/msg/Image").find("uint32 height"),
            std::string::npos);
}
