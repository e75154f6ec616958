// Hand-crafted logs whose length fields lie: every length the reader reads (the record length of
// each kind, the strings and maps inside Header, Schema and Channel, a Chunk's sizes and the
// records inside it, a Message too short for its header) is checked against what is there and
// against McapLimits before anything is allocated. Each case runs in a child process under a
// small address-space limit, so a reader that trusted a length would fail (bad_alloc) or be
// killed instead of taking 12 GB and a minute, as it did.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>

#include "cli_run.hpp"
#include "mcap_format.hpp"
#include "mcap_reader.hpp"
#include "test_files.hpp"

#ifdef TETHER_RECORD_HAVE_ZSTD
#include <zstd.h>
#endif
#ifdef TETHER_RECORD_HAVE_LZ4
#include <lz4frame.h>
#endif

using namespace tether::record;
using namespace tether::record::mcap;

namespace {

const std::string kMagicText(reinterpret_cast<const char*>(kMagic), kMagicSize);

std::string header_record(const std::string& profile = "", const std::string& library = "crafted") {
  RecordBuilder h;
  h.str(profile);
  h.str(library);
  return h.record(kHeader);
}

std::string schema_body(uint16_t id = 1) {
  RecordBuilder s;
  s.u16(id);
  s.str("tether.Target");
  s.str("jsonschema");
  s.str("{}");
  return s.body();
}

std::string channel_body(uint16_t id = 3, const std::map<std::string, std::string>& meta = {}) {
  RecordBuilder c;
  c.u16(id);
  c.u16(1);
  c.str("/measurement");
  c.str("json");
  c.string_map(meta);
  return c.body();
}

std::string message_record(uint16_t channel, int i) {
  RecordBuilder m;
  m.u16(channel);
  m.u32(static_cast<uint32_t>(i));
  m.u64(100 + static_cast<uint64_t>(i));
  m.u64(100 + static_cast<uint64_t>(i));
  const std::string data = "{\"i\":" + std::to_string(i) + "}";
  m.bytes(data.data(), data.size());
  return m.record(kMessage);
}

// opcode + length + body, with the length given (a lie, or the truth).
std::string raw_record(uint8_t op, uint64_t length, const std::string& body) {
  RecordBuilder r;
  r.u8(op);
  r.u64(length);
  r.bytes(body.data(), body.size());
  return r.body();
}

// A whole log around `data` records: Header first, DataEnd (no CRC), an empty summary, Footer.
std::string log_of(const std::string& data) {
  RecordBuilder end, footer;
  end.u32(0);
  footer.u64(0);
  footer.u64(0);
  footer.u32(0);
  return kMagicText + header_record() + data + end.record(kDataEnd) + footer.record(kFooter) +
         kMagicText;
}

std::string defined_channel() {
  return raw_record(kSchema, schema_body().size(), schema_body()) +
         raw_record(kChannel, channel_body().size(), channel_body());
}

std::string records_of(int messages) {
  std::string r = raw_record(kSchema, schema_body().size(), schema_body()) +
                  raw_record(kChannel, channel_body().size(), channel_body());
  for (int i = 0; i < messages; ++i) r += message_record(3, i);
  return r;
}

std::string compress(const std::string& compression, const std::string& records) {
  std::string out;
#ifdef TETHER_RECORD_HAVE_ZSTD
  if (compression == "zstd") {
    out.resize(ZSTD_compressBound(records.size()));
    out.resize(ZSTD_compress(out.data(), out.size(), records.data(), records.size(), 3));
  }
#endif
#ifdef TETHER_RECORD_HAVE_LZ4
  if (compression == "lz4") {
    out.resize(LZ4F_compressFrameBound(records.size(), nullptr));
    out.resize(LZ4F_compressFrame(out.data(), out.size(), records.data(), records.size(), nullptr));
  }
#endif
  if (compression.empty()) out = records;
  return out;
}

// A Chunk record's body; `declared` the uncompressed size it states.
std::string chunk_body(const std::string& compression, const std::string& records,
                       uint64_t declared, uint32_t compression_length_lie = 0,
                       uint64_t records_length_lie = 0) {
  const std::string stored = compress(compression, records);
  RecordBuilder c;
  c.u64(100);
  c.u64(200);
  c.u64(declared);
  c.u32(crc32_update(0, records.data(), records.size()));
  if (compression_length_lie) {
    c.u32(compression_length_lie);
    c.bytes(compression.data(), compression.size());
  } else {
    c.str(compression);
  }
  c.u64(records_length_lie ? records_length_lie : stored.size());
  c.bytes(stored.data(), stored.size());
  return c.body();
}

std::string chunk_record(const std::string& body) { return raw_record(kChunk, body.size(), body); }

struct Scan {
  bool threw = false;
  std::string problem, error;
  bool complete = false, damaged = false;
  size_t messages = 0, intact = 0;
  double seconds = 0;
  long max_rss_kb = 0;
  int child_status = 0;
};

// Reads `bytes` as a log in a child process limited to its present address space plus
// 384 MiB, and reports what the reader said.
Scan scan_in_child(const std::string& bytes) {
  const std::string path = rtest::temp_path("crafted.mcap");
  rtest::spit(path, bytes);
  const std::string report = rtest::temp_path("crafted.report");
  std::remove(report.c_str());
  const pid_t pid = ::fork();
  if (pid == 0) {
    size_t vm_kb = 0;
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);)
      if (line.rfind("VmSize:", 0) == 0) vm_kb = std::stoul(line.substr(7));
    rlimit lim{};
    lim.rlim_cur = lim.rlim_max = (vm_kb << 10) + (size_t{384} << 20);
    ::setrlimit(RLIMIT_AS, &lim);
    std::ofstream out(report);
    const auto t0 = std::chrono::steady_clock::now();
    try {
      McapReader r(path);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      out << "ok\n" << r.status().complete << "\n" << r.status().damaged << "\n"
          << r.messages().size() << "\n" << r.status().intact_messages << "\n" << s << "\n"
          << r.status().problem << "\n";
    } catch (const std::exception& e) {
      out << "threw\n" << e.what() << "\n";
    }
    out.close();
    ::_exit(0);
  }
  Scan s;
  rusage usage{};
  ::wait4(pid, &s.child_status, 0, &usage);
  s.max_rss_kb = usage.ru_maxrss;
  std::ifstream in(report);
  std::string kind;
  std::getline(in, kind);
  if (kind == "ok") {
    std::string line;
    std::getline(in, line), s.complete = line == "1";
    std::getline(in, line), s.damaged = line == "1";
    std::getline(in, line), s.messages = std::stoul(line);
    std::getline(in, line), s.intact = std::stoul(line);
    std::getline(in, line), s.seconds = std::stod(line);
    std::getline(in, s.problem);
  } else {
    s.threw = true;
    std::getline(in, s.error);
    if (kind.empty()) s.error = "the child died (status " + std::to_string(s.child_status) + ")";
  }
  return s;
}

// The scan stopped at a corrupt record of this kind at this offset, quickly and small.
void expect_refused(const std::string& bytes, const std::string& kind, uint64_t offset,
                    const std::string& why) {
  const Scan s = scan_in_child(bytes);
  ASSERT_FALSE(s.threw) << s.error;
  EXPECT_FALSE(s.complete);
  EXPECT_TRUE(s.damaged) << s.problem;
  EXPECT_NE(s.problem.find("corrupt " + kind + " record at byte " + std::to_string(offset)),
            std::string::npos)
      << s.problem;
  EXPECT_NE(s.problem.find(why), std::string::npos) << s.problem;
  EXPECT_LT(s.seconds, 2.0) << s.problem;
}

// Offset of the first record after the Header.
uint64_t after_header() { return kMagicSize + header_record().size(); }

}  // namespace

TEST(McapLimits, ChunkDeclaring12GBUncompressedIsRefusedWithoutAllocating) {
  // The log of the report: 1.2 kB, a zstd chunk that declares 12 GB.
  const std::vector<std::string> compressions = {
#ifdef TETHER_RECORD_HAVE_ZSTD
      "zstd",
#endif
#ifdef TETHER_RECORD_HAVE_LZ4
      "lz4",
#endif
  };
  if (compressions.empty()) GTEST_SKIP() << "built without zstd and lz4";
  for (const std::string& c : compressions)
    for (uint64_t declared : {uint64_t{12'000'000'000}, uint64_t{1} << 40, uint64_t{1} << 62,
                              ~uint64_t{0}}) {
      const std::string bytes = log_of(chunk_record(chunk_body(c, records_of(20), declared)));
      EXPECT_LT(bytes.size(), 2000u);
      SCOPED_TRACE(c + " declaring " + std::to_string(declared));
      expect_refused(bytes, "Chunk", after_header(), "over this reader's limit of 1073741824 bytes (1 GiB) per chunk");
    }
}

TEST(McapLimits, ChunkDeclaringMoreThanItsCompressionCanGiveIsRefused) {
  for (const std::string& c : {std::string("zstd"), std::string("lz4")}) {
    if (compress(c, "x").empty()) continue;  // not built in
    const std::string records = records_of(20);
    const uint64_t stored = compress(c, records).size();
    const uint64_t ratio = c == "lz4" ? McapLimits::kMaxLz4Ratio : McapLimits::kMaxZstdRatio;
    // Under 1 GiB, but more than `stored` bytes of this format can expand to.
    const uint64_t declared = ratio * stored + 65;
    ASSERT_LT(declared, McapLimits::kMaxChunkBytes);
    SCOPED_TRACE(c);
    expect_refused(log_of(chunk_record(chunk_body(c, records, declared))), "Chunk",
                   after_header(), "which expands at most " + std::to_string(ratio) + " times");
    // Plausible sizes that are wrong: decompressing tells (output buffer of the declared size).
    expect_refused(log_of(chunk_record(chunk_body(c, records, records.size() - 1))), "Chunk",
                   after_header(), c + " chunk does not decompress to its " +
                                       std::to_string(records.size() - 1) + " bytes");
    expect_refused(log_of(chunk_record(chunk_body(c, records, records.size() + 100))), "Chunk",
                   after_header(), c + " chunk does not decompress to its " +
                                       std::to_string(records.size() + 100) + " bytes");
  }
}

TEST(McapLimits, ChunkFieldLengthsAreCheckedAgainstTheRecord) {
  const std::string records = records_of(5);
  // The compression string's length, and the records' length.
  expect_refused(log_of(chunk_record(chunk_body("", records, records.size(), 0xFFFFFFF0u))),
                 "Chunk", after_header(), "field 'chunk.compression' needs 4294967280 bytes");
  expect_refused(log_of(chunk_record(chunk_body("", records, records.size(), 0, uint64_t{1} << 61))),
                 "Chunk", after_header(), "field 'chunk.records' needs 2305843009213693952 bytes");
  // An uncompressed chunk must hold what it declares.
  expect_refused(log_of(chunk_record(chunk_body("", records, uint64_t{12'000'000'000}))), "Chunk",
                 after_header(), "says it holds 12000000000");
  // A record inside the chunk whose length overruns the chunk.
  std::string inner = records_of(3);
  inner += raw_record(kMessage, uint64_t{1} << 50, "");
  expect_refused(log_of(chunk_record(chunk_body("", inner, inner.size()))), "Chunk",
                 after_header(), "chunk record overruns its chunk");
  // A schema inside the chunk whose name length overruns its record.
  std::string bad_schema = schema_body();
  bad_schema[2] = '\xFF', bad_schema[3] = '\xFF', bad_schema[4] = '\xFF', bad_schema[5] = '\x7F';
  const std::string in_chunk = raw_record(kSchema, bad_schema.size(), bad_schema);
  expect_refused(log_of(chunk_record(chunk_body("", in_chunk, in_chunk.size()))), "Chunk",
                 after_header(), "field 'schema.name' needs 2147483647 bytes");
}

TEST(McapLimits, RecordLengthsAreCheckedAgainstTheFileAndTheLimit) {
  const uint64_t at = after_header();
  // Records read whole: a length over the limit is refused before reading, whatever the file.
  for (uint8_t op : {kSchema, kChannel, kChunk, kDataEnd, kFooter}) {
    SCOPED_TRACE(opcode_name(op));
    expect_refused(kMagicText + header_record() + raw_record(op, uint64_t{1} << 40, "xxxx"),
                   opcode_name(op), at, "over this reader's limit of 1073741824 bytes (1 GiB)");
  }
  // The Header too (it is the first record).
  expect_refused(kMagicText + raw_record(kHeader, ~uint64_t{0}, "xxxx"), "Header", kMagicSize,
                 "over this reader's limit");
  // Streamed records (Message, Attachment, indexes): a length past the end of the file is a cut
  // end, named with the kind, offset and the bytes announced and left; nothing is allocated.
  for (uint8_t op : {kMessage, kAttachment, kMessageIndex, kStatistics, kMetadata}) {
    SCOPED_TRACE(opcode_name(op));
    const std::string bytes =
        kMagicText + header_record() + defined_channel() + raw_record(op, uint64_t{1} << 62, "abc");
    const Scan s = scan_in_child(bytes);
    ASSERT_FALSE(s.threw) << s.error;
    EXPECT_NE(s.problem.find(std::string("file ends inside a ") + opcode_name(op) +
                             " record at byte " + std::to_string(at + defined_channel().size()) +
                             " (4611686018427387904 bytes announced, 3 left)"),
              std::string::npos)
        << s.problem;
  }
  // An unknown opcode whose length runs past the file: damaged (a cut keeps the opcode).
  const Scan u = scan_in_child(kMagicText + header_record() + raw_record(0x42, 1u << 20, "abc"));
  EXPECT_TRUE(u.damaged);
  EXPECT_NE(u.problem.find("corrupt record at byte " + std::to_string(at) + ": unknown opcode 0x42"),
            std::string::npos)
      << u.problem;
}

TEST(McapLimits, StringAndMapLengthsInsideRecordsAreChecked) {
  const uint64_t at = after_header();
  auto with_u32 = [](std::string body, size_t pos, uint32_t v) {
    for (int i = 0; i < 4; ++i) body[pos + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
    return body;
  };
  // Header: profile, library.
  {
    std::string h = header_record().substr(kRecordPrefix);
    expect_refused(kMagicText + raw_record(kHeader, h.size(), with_u32(h, 0, 0xFFFFFFFFu)), "Header",
                   kMagicSize, "field 'header.profile' needs 4294967295 bytes");
    expect_refused(kMagicText + raw_record(kHeader, h.size(), with_u32(h, 4, 1u << 31)), "Header",
                   kMagicSize, "field 'header.library' needs 2147483648 bytes");
  }
  // Schema: name (after the id), encoding, data.
  const std::string s = schema_body();
  const size_t name = 2, encoding = name + 4 + 13, data = encoding + 4 + 10;
  for (const auto& [pos, field] : {std::pair{name, "schema.name"}, std::pair{encoding, "schema.encoding"},
                                   std::pair{data, "schema.data"}}) {
    const std::string b = with_u32(s, pos, 0xFFFFFF00u);
    expect_refused(log_of(raw_record(kSchema, b.size(), b)), "Schema", at,
                   std::string("field '") + field + "' needs 4294967040 bytes");
  }
  // Channel: topic, message encoding, metadata map, a key and a value inside it.
  const std::string c = channel_body(3, {{"k", "v"}});
  const size_t topic = 4, enc = topic + 4 + 12, map = enc + 4 + 4, key = map + 4, value = key + 4 + 1;
  for (const auto& [pos, field] :
       {std::pair{topic, "channel.topic"}, std::pair{enc, "channel.message_encoding"},
        std::pair{map, "channel.metadata"}, std::pair{key, "channel.metadata"},
        std::pair{value, "channel.metadata"}}) {
    const std::string b = with_u32(c, pos, 0xFFFFFF00u);
    const std::string bytes = log_of(raw_record(kSchema, s.size(), s) + raw_record(kChannel, b.size(), b));
    expect_refused(bytes, "Channel", at + kRecordPrefix + s.size(),
                   std::string("field '") + field + "' needs 4294967040 bytes");
  }
  // A Message too short for its header.
  const std::string m = message_record(3, 0).substr(kRecordPrefix, 10);
  expect_refused(log_of(defined_channel() + raw_record(kMessage, m.size(), m)), "Message",
                 at + defined_channel().size(), "field 'message.log_time' needs 8 bytes, record has 4 left");
}

TEST(McapLimits, SkippedRecordsAreNotParsedSoTheirLengthsCannotHurt) {
  // An Attachment and a Metadata record whose inner lengths lie, with true record lengths:
  // the reader skips them (streamed through the CRC) and reads the log whole.
  RecordBuilder a;
  a.u64(1);
  a.u64(2);
  a.u32(0xFFFFFFFFu);  // name length
  a.bytes("x", 1);
  RecordBuilder meta;
  meta.u32(0xFFFFFFF0u);
  const std::string bytes =
      log_of(defined_channel() + a.record(kAttachment) + message_record(3, 0) +
             meta.record(kMetadata) + message_record(3, 1));
  const Scan s = scan_in_child(bytes);
  ASSERT_FALSE(s.threw) << s.error;
  EXPECT_TRUE(s.complete) << s.problem;
  EXPECT_EQ(s.messages, 2u);
}

TEST(McapLimits, ReadDataRefusesAPayloadOverTheLimit) {
  McapMessageRef ref;
  ref.data_offset = 0;
  ref.data_size = McapLimits::kMaxRecordBytes + 1;
  const std::string path = rtest::temp_path("small_for_ref.mcap");
  rtest::spit(path, log_of(records_of(1)));
  McapReader r(path);
  try {
    r.read_data(ref);
    FAIL() << "expected McapError";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("over this reader's limit"), std::string::npos) << e.what();
  }
}

TEST(McapLimits, IntactMessagesOfALogDamagedInItsSecondChunk) {
  // Three chunks with CRCs; the second one's records are flipped: the first chunk's messages
  // are intact, the rest are not read.
  const std::string first = records_of(4);
  std::string second;
  for (int i = 4; i < 8; ++i) second += message_record(3, i);
  std::string body2 = chunk_body("", second, second.size());
  body2[body2.size() - 3] ^= 0x20;  // inside the last message's payload: CRC mismatch
  std::string third;
  for (int i = 8; i < 12; ++i) third += message_record(3, i);
  const std::string bytes = log_of(chunk_record(chunk_body("", first, first.size())) +
                                   chunk_record(body2) +
                                   chunk_record(chunk_body("", third, third.size())));
  const Scan s = scan_in_child(bytes);
  ASSERT_FALSE(s.threw) << s.error;
  EXPECT_TRUE(s.damaged);
  EXPECT_NE(s.problem.find("chunk CRC mismatch"), std::string::npos) << s.problem;
  EXPECT_EQ(s.messages, 4u);
  EXPECT_EQ(s.intact, 4u);
}

TEST(McapLimits, LogInfoOnTheReportedLogIsFastAndNamesFileKindAndOffset) {
  // `tether log info` through the real CLI: exit 2 at once, the file, record kind and offset
  // named, no "basic_string::_M_create".
  for (uint64_t declared : {uint64_t{12'000'000'000}, ~uint64_t{0}}) {
    const std::string path = rtest::temp_path("12gb.mcap");
#ifdef TETHER_RECORD_HAVE_ZSTD
    rtest::spit(path, log_of(chunk_record(chunk_body("zstd", records_of(20), declared))));
#else
    rtest::spit(path, log_of(chunk_record(chunk_body("", records_of(20), declared))));
#endif
    const auto t0 = std::chrono::steady_clock::now();
    const tether_test::CliRun r = tether_test::run_tether("log info " + path);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_LT(s, 10.0);
    EXPECT_NE(r.err.find("error: '" + path + "': truncated log: read 0 messages"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("corrupt Chunk record at byte " + std::to_string(after_header())),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find("_M_create"), std::string::npos) << r.err;
  }
}

TEST(McapLimits, ALengthRunningPastTheFooterOfAClosedLogIsDamageNotACut) {
  // A flipped high byte of a Message's length looks like a cut end ("file ends inside a
  // Message record"), but the file still ends with its Footer and closing magic.
  std::string data = defined_channel();
  for (int i = 0; i < 5; ++i) data += message_record(3, i);
  const std::string whole = log_of(data);
  const uint64_t third = after_header() + defined_channel().size() + 2 * message_record(3, 0).size();
  std::string flipped = whole;
  flipped[third + 1 + 5] = '\x40';  // length byte 5: 2^46 more
  const Scan s = scan_in_child(flipped);
  ASSERT_FALSE(s.threw) << s.error;
  EXPECT_TRUE(s.damaged) << s.problem;
  EXPECT_EQ(s.messages, 2u);
  EXPECT_EQ(s.intact, 0u);  // no CRC vouches for the two read
  EXPECT_NE(s.problem.find("file ends inside a Message record at byte " + std::to_string(third)),
            std::string::npos) << s.problem;
  EXPECT_NE(s.problem.find("so it was not cut short: that length is damaged"), std::string::npos)
      << s.problem;
  // The same bytes cut before the footer are a cut end, as before.
  const Scan cut = scan_in_child(flipped.substr(0, flipped.size() - 40));
  EXPECT_FALSE(cut.damaged) << cut.problem;
  EXPECT_EQ(cut.intact, 2u);
}
