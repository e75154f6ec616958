// The MCAP file layer: what the writer puts on disk, what the reader gets back, and how the
// reader behaves on every prefix and on damaged bytes of a log.
#include <gtest/gtest.h>

#include <csignal>
#include <cstdio>
#include <sys/resource.h>
#include <filesystem>
#include <fstream>
#include <random>

#include "mcap_format.hpp"
#include "mcap_reader.hpp"
#include "mcap_writer.hpp"
#include "test_files.hpp"

#ifdef TETHER_RECORD_HAVE_ZSTD
#include <zstd.h>
#endif

using namespace tether::record;
using rtest::slurp;
using rtest::spit;
using rtest::temp_path;

namespace {

struct Written {
  uint16_t channel;
  uint64_t time;
  std::string data;
  uint64_t end_offset;  // file size once this message was written
};

// Unchunked, flushed per message (flush: true): each record reaches the file as it is written.
McapWriterOptions unchunked() {
  McapWriterOptions o;
  o.flush_each_message = true;
  return o;
}

// A small unchunked log: two schemas, three channels, 12 messages of various sizes (one empty).
std::vector<Written> write_small_log(const std::string& path) {
  McapWriter w(path, unchunked());
  const uint16_t s1 = w.add_schema("tether.Target", "jsonschema", R"({"type":"object"})");
  const uint16_t s2 = w.add_schema("foxglove.CompressedImage", "jsonschema", R"({"title":"x"})");
  EXPECT_EQ(w.add_schema("tether.Target", "jsonschema", R"({"type":"object"})"), s1);
  const uint16_t a = w.add_channel(s1, "/target", "json", {{"tether_type", "Target"}});
  const uint16_t b = w.add_channel(s2, "/camera", "json", {{"tether_type", "Image"}});
  const uint16_t c = w.add_channel(0, "/raw", "json");
  std::vector<Written> out;
  for (int i = 0; i < 12; ++i) {
    const uint16_t ch = i % 3 == 0 ? a : i % 3 == 1 ? b : c;
    std::string data = i == 5 ? "" : std::string(static_cast<size_t>(3 + 17 * i), static_cast<char>('a' + i));
    const uint64_t t = 1000 + static_cast<uint64_t>(i) * 10;
    w.write_message(ch, static_cast<uint32_t>(i), t, t + 1, data);
    out.push_back({ch, t, data, w.bytes_written()});
  }
  w.close();
  return out;
}

}  // namespace

TEST(McapFormat, Crc32MatchesTheStandardCheckValue) {
  EXPECT_EQ(mcap::crc32_update(0, "123456789", 9), 0xCBF43926u);
  const uint32_t part = mcap::crc32_update(0, "1234", 4);
  EXPECT_EQ(mcap::crc32_update(part, "56789", 5), 0xCBF43926u);
}

TEST(McapWriter, FileStartsAndEndsWithTheMagicAndReadsBackComplete) {
  const std::string path = temp_path("small.mcap");
  const std::vector<Written> written = write_small_log(path);
  const std::string bytes = slurp(path);
  const std::string magic(reinterpret_cast<const char*>(mcap::kMagic), mcap::kMagicSize);
  EXPECT_EQ(bytes.substr(0, 8), magic);
  EXPECT_EQ(bytes.substr(bytes.size() - 8), magic);
  EXPECT_EQ(static_cast<uint8_t>(bytes[8]), mcap::kHeader);

  McapReader r(path);
  EXPECT_TRUE(r.status().complete) << r.status().problem;
  EXPECT_TRUE(r.status().data_crc_checked);
  EXPECT_TRUE(r.status().summary_crc_checked);
  EXPECT_EQ(r.library(), "tether-record");
  ASSERT_EQ(r.schemas().size(), 2u);
  ASSERT_EQ(r.channels().size(), 3u);
  EXPECT_EQ(r.find_topic("/target")->metadata.at("tether_type"), "Target");
  EXPECT_EQ(r.schema_of(*r.find_topic("/camera"))->name, "foxglove.CompressedImage");
  EXPECT_EQ(r.schema_of(*r.find_topic("/raw")), nullptr);
  ASSERT_EQ(r.messages().size(), written.size());
  for (size_t i = 0; i < written.size(); ++i) {
    EXPECT_EQ(r.messages()[i].channel_id, written[i].channel);
    EXPECT_EQ(r.messages()[i].sequence, i);
    EXPECT_EQ(r.messages()[i].log_time, written[i].time);
    EXPECT_EQ(r.messages()[i].publish_time, written[i].time + 1);
    EXPECT_EQ(r.read_data(r.messages()[i]), written[i].data);
  }
}

TEST(McapWriter, RefusesDuplicateTopicsAndUnknownChannels) {
  McapWriter w(temp_path("dup.mcap"));
  w.add_channel(0, "/a", "json");
  EXPECT_THROW(w.add_channel(0, "/a", "json"), McapError);
  EXPECT_THROW(w.add_channel(7, "/b", "json"), McapError);
  EXPECT_THROW(w.write_message(3, 0, 0, 0, "x"), McapError);
}

// A disk that fills while the tail is written: close() says so once, and the writer is then
// closed (a second close(), as the destructor makes, must not append a second tail).
TEST(McapWriter, ACloseThatFailsClosesTheFileAndIsNotRetried) {
  // The file may grow to 4 KiB: the header and the channel fit, the 64 KiB chunk that
  // close() writes does not (EFBIG; SIGXFSZ ignored so that the write fails instead).
  const std::string path = temp_path("full.mcap");
  McapWriterOptions o;
  o.compression = "none";
  McapWriter w(path, o);
  const uint16_t c = w.add_channel(0, "/a", "json");
  w.write_message(c, 0, 1, 1, std::string(64 * 1024, 'x'));
  struct rlimit was {};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &was), 0);
  auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = was;
  small.rlim_cur = 4096;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  bool threw = false;
  try {
    w.close();
  } catch (const McapError&) {
    threw = true;
  }
  setrlimit(RLIMIT_FSIZE, &was);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_TRUE(threw);
  const auto size = std::filesystem::file_size(path);
  EXPECT_NO_THROW(w.close());  // closed: nothing more is written
  EXPECT_EQ(std::filesystem::file_size(path), size);
  EXPECT_THROW(w.write_message(c, 1, 2, 2, "y"), McapError);  // "is closed"
}

TEST(McapWriter, UnwritablePathIsAClearError) {
  try {
    McapWriter w("/nonexistent-dir/x.mcap");
    FAIL() << "expected McapError";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.mcap"), std::string::npos);
  }
}

TEST(McapReader, EveryTruncationGivesTheReadablePrefixAndNeverThrows) {
  const std::string path = temp_path("whole.mcap");
  const std::vector<Written> written = write_small_log(path);
  const std::string bytes = slurp(path);
  const std::string cut = temp_path("cut.mcap");
  for (size_t n = 0; n < bytes.size(); ++n) {
    spit(cut, bytes.substr(0, n));
    McapReader r(cut);  // must not throw: every prefix is a prefix of a valid log
    ASSERT_FALSE(r.status().complete) << "prefix of " << n << " bytes";
    ASSERT_FALSE(r.status().problem.empty());
    size_t expected = 0;
    while (expected < written.size() && written[expected].end_offset <= n) ++expected;
    ASSERT_EQ(r.messages().size(), expected) << "prefix of " << n << " bytes";
    for (size_t i = 0; i < expected; ++i) ASSERT_EQ(r.read_data(r.messages()[i]), written[i].data);
    ASSERT_LE(r.status().readable_bytes, n);
    const std::string text = r.status().describe(r.messages().size());
    ASSERT_EQ(text.rfind("truncated log: read " + std::to_string(expected) + " messages up to byte", 0), 0u)
        << text;
  }
}

TEST(McapReader, DamagedBytesNeverCrashAndKeepAnIntactPrefix) {
  const std::string path = temp_path("whole2.mcap");
  const std::vector<Written> written = write_small_log(path);
  const std::string bytes = slurp(path);
  const std::string bad = temp_path("bad.mcap");
  std::mt19937 rng(7);
  for (size_t pos = 8; pos < bytes.size(); ++pos) {
    std::string b = bytes;
    b[pos] = static_cast<char>(b[pos] ^ (1 + rng() % 255));
    spit(bad, b);
    McapReader r(bad);
    // Any flip is caught (payload flips by the data section CRC, summary flips by the summary
    // CRC), and the messages that end before the damaged byte are all read back intact.
    ASSERT_FALSE(r.status().complete) << "flip at byte " << pos;
    size_t intact = 0;
    while (intact < written.size() && written[intact].end_offset <= pos) ++intact;
    ASSERT_GE(r.messages().size(), intact) << "flip at byte " << pos;
    for (size_t i = 0; i < intact; ++i) ASSERT_EQ(r.read_data(r.messages()[i]), written[i].data);
  }
}

TEST(McapReader, NotMcapIsAnErrorNamingTheFile) {
  const std::string path = temp_path("text.mcap");
  spit(path, "name,value\n1,2\n");
  try {
    McapReader r(path);
    FAIL() << "expected McapError";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("not an MCAP log"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  EXPECT_THROW(McapReader("/nonexistent.mcap"), McapError);
}

TEST(McapReader, MissingFooterFromAnUnclosedWriterStillReadsEveryMessage) {
  const std::string path = temp_path("unclosed.mcap");
  std::string bytes;
  {
    McapWriter w(path, unchunked());
    const uint16_t c = w.add_channel(0, "/x", "json");
    for (int i = 0; i < 5; ++i) w.write_message(c, i, i, i, "{}");
    bytes = slurp(path);  // what a kill at this point leaves: flushed, no summary
  }
  spit(path, bytes);
  McapReader r(path);
  EXPECT_FALSE(r.status().complete);
  EXPECT_EQ(r.messages().size(), 5u);
  EXPECT_NE(r.status().describe(5).find("no DataEnd"), std::string::npos);
}

TEST(ReadChannel, GivesDecodedJsonInTimeOrderAndListsTopicsWhenMissing) {
  const std::string path = temp_path("channel.mcap");
  {
    McapWriter w(path);
    const uint16_t s = w.add_schema("tether.Target", "jsonschema", "{}");
    const uint16_t c = w.add_channel(s, "/measurement", "json", {{"tether_type", "Target"}});
    w.add_channel(s, "/filtered", "json", {{"tether_type", "Target"}});
    w.write_message(c, 0, 300, 300, R"({"v":3})");
    w.write_message(c, 1, 100, 100, R"({"v":1})");
    w.write_message(c, 2, 200, 200, R"({"v":2})");
  }
  McapStatus st;
  auto msgs = read_channel(path, "/measurement", &st);
  EXPECT_TRUE(st.complete);
  ASSERT_EQ(msgs.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(msgs[i].stamp_ns, 100 * (i + 1));
    EXPECT_EQ(msgs[i].json["v"], i + 1);
    EXPECT_EQ(msgs[i].schema, "tether.Target");
    EXPECT_EQ(msgs[i].tether_type, "Target");
  }
  try {
    read_channel(path, "/measurment");
    FAIL();
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("/measurement, /filtered"), std::string::npos) << e.what();
  }
}

namespace {

// A log as another writer makes it: records inside one chunk (compressed or not), message
// indexes after it, a DataEnd without CRC and an empty summary.
std::string chunked_log(const std::string& compression, int messages) {
  using namespace tether::record::mcap;
  RecordBuilder inner_schema, inner_channel;
  inner_schema.u16(1);
  inner_schema.str("tether.Target");
  inner_schema.str("jsonschema");
  inner_schema.str("{}");
  inner_channel.u16(3);
  inner_channel.u16(1);
  inner_channel.str("/measurement");
  inner_channel.str("json");
  inner_channel.string_map({});
  std::string records = inner_schema.record(kSchema) + inner_channel.record(kChannel);
  for (int i = 0; i < messages; ++i) {
    RecordBuilder m;
    m.u16(3);
    m.u32(i);
    m.u64(100 + i);
    m.u64(100 + i);
    const std::string data = "{\"i\":" + std::to_string(i) + "}";
    m.bytes(data.data(), data.size());
    records += m.record(kMessage);
  }
  std::string stored = records;
#ifdef TETHER_RECORD_HAVE_ZSTD
  if (compression == "zstd") {
    stored.resize(ZSTD_compressBound(records.size()));
    stored.resize(ZSTD_compress(stored.data(), stored.size(), records.data(), records.size(), 3));
  }
#endif
  RecordBuilder chunk;
  chunk.u64(100);
  chunk.u64(100 + messages - 1);
  chunk.u64(records.size());
  chunk.u32(crc32_update(0, records.data(), records.size()));
  chunk.str(compression);
  chunk.u64(stored.size());
  chunk.bytes(stored.data(), stored.size());
  RecordBuilder header, index, end, footer;
  header.str("");
  header.str("another writer");
  index.u16(3);
  index.u32(0);  // an empty message index: readers skip it
  end.u32(0);
  footer.u64(0);
  footer.u64(0);
  footer.u32(0);
  const std::string magic(reinterpret_cast<const char*>(kMagic), kMagicSize);
  return magic + header.record(kHeader) + chunk.record(kChunk) + index.record(kMessageIndex) +
         end.record(kDataEnd) + footer.record(kFooter) + magic;
}

}  // namespace

TEST(McapReader, ReadsChunkedLogsOfOtherWriters) {
  std::vector<std::string> compressions = {""};
#ifdef TETHER_RECORD_HAVE_ZSTD
  compressions.push_back("zstd");
#endif
  for (const std::string& c : compressions) {
    const std::string path = temp_path("chunked.mcap");
    spit(path, chunked_log(c, 7));
    McapReader r(path);
    EXPECT_TRUE(r.status().complete) << c << ": " << r.status().problem;
    ASSERT_EQ(r.messages().size(), 7u) << c;
    const auto msgs = read_channel(path, "/measurement");
    ASSERT_EQ(msgs.size(), 7u);
    for (int i = 0; i < 7; ++i) EXPECT_EQ(msgs[i].json["i"], i) << c;
  }
  // lz4 is read too (record_mcap_core_compression_test); a compression no one reads is named.
  const std::string path = temp_path("bz2.mcap");
  spit(path, chunked_log("bz2", 3));
  McapReader r(path);
  EXPECT_FALSE(r.status().complete);
  EXPECT_NE(r.status().problem.find("'bz2' is not supported"), std::string::npos) << r.status().problem;
}
