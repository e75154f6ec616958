// Writes the seed corpus of the MCAP reader's fuzz target (corpus/mcap_reader/): logs of every
// recordable type written by the project's own writer and codecs, the same log cut short, and
// hand-built chunked logs (uncompressed, zstd, lz4) whose CRCs are 0, so that the fuzzer's
// changes inside a chunk are read rather than refused by a CRC.
// Usage: make_mcap_seeds FOLDER   (the fuzz_seeds target builds it; docs/fuzzing.md)
#include <zstd.h>
#include <lz4frame.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <opencv2/core.hpp>

#include <tether/framework_messages.hpp>
#include <tether/json_messages.hpp>

#include "mcap_format.hpp"
#include "mcap_writer.hpp"
#include "packet_codec.hpp"
#include "rosbag2.hpp"

namespace fs = std::filesystem;
using namespace tether;
using namespace tether::record;
using namespace tether::msgs;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

template <class T>
Packet packet(T value, int64_t stamp) {
  return Packet::of(std::make_shared<const T>(std::move(value)), stamp);
}

// A log of every recordable type, one or two messages each, through McapWriter (`o`: chunked,
// compressed, small chunks; or unchunked).
void write_all_types(const fs::path& path, ImageFormat image_format,
                     const McapWriterOptions& options) {
  McapWriter w(path.string(), options);
  ImageEncodeOptions image_settings;
  image_settings.format = image_format;
  const CodecOptions images = codec_options(image_settings);
  int64_t stamp = 1'000'000'000;
  uint32_t seq = 0;
  auto put = [&](const std::string& type, const std::string& topic, const Packet& p) {
    const ChannelEncoding e = channel_encoding(type, images);
    // The schema texts are not read (and would make the seeds 50 kB): "{}" stands in.
    const uint16_t schema = w.add_schema(e.schema_name, e.schema_encoding, "{}");
    const uint16_t channel =
        w.add_channel(schema, topic, e.message_encoding, {{"tether_type", type}});
    w.write_message(channel, seq++, static_cast<uint64_t>(p.stamp_ns),
                    static_cast<uint64_t>(p.stamp_ns), encode_packet(p, images));
    return channel;
  };
  Target t;
  t.present = true;
  t.center = {160, 120};
  t.area = 400;
  t.box = {140, 80, 40, 120};
  t.confidence = 0.9;
  t.id = 1;
  const uint16_t targets = put("Target", "/target", packet(t, stamp));
  t.center = {162, 121};
  w.write_message(targets, seq++, stamp + 40'000'000, stamp + 40'000'000,
                  encode_packet(packet(t, stamp + 40'000'000), images));
  GroundTruth g;
  g.present = true;
  put("GroundTruth", "/truth", packet(g, stamp));
  Window win;
  win.box = {10, 10, 50, 50};
  put("Window", "/window", packet(win, stamp));
  StateEstimate s;
  s.x = Eigen::VectorXd::Zero(4);
  s.P = Eigen::MatrixXd::Identity(4, 4);
  s.labels = {"x", "y", "vx", "vy"};
  put("StateEstimate", "/state", packet(s, stamp));
  put("VelocityCommand", "/cmd_vel", packet(VelocityCommand{0.2, -0.1}, stamp));
  PanTiltCommand pt;
  pt.pan = 0.1;
  put("PanTiltCommand", "/pan_tilt", packet(pt, stamp));
  OdometryPose o;
  o.theta = 0.5;
  put("OdometryPose", "/odom", packet(o, stamp));
  Image img;
  img.pixels = cv::Mat(4, 6, CV_8UC3, cv::Scalar(10, 200, 30));
  put("Image", "/image", packet(img, stamp));
  DepthImage d;
  d.depth = cv::Mat(2, 3, CV_32FC1, cv::Scalar(1.5));
  put("DepthImage", "/depth", packet(d, stamp));
  w.close();
}

std::string record(uint8_t op, mcap::RecordBuilder& b) { return b.record(op); }

// magic, Header, `data` records, DataEnd, Footer, magic; every CRC 0 (not checked).
std::string log_of(const std::string& data) {
  mcap::RecordBuilder header;
  header.str("");
  header.str("fuzz-seeds");
  mcap::RecordBuilder data_end;
  data_end.u32(0);
  mcap::RecordBuilder footer;
  footer.u64(0);
  footer.u64(0);
  footer.u32(0);
  const std::string magic(reinterpret_cast<const char*>(mcap::kMagic), mcap::kMagicSize);
  return magic + record(mcap::kHeader, header) + data + record(mcap::kDataEnd, data_end) +
         record(mcap::kFooter, footer) + magic;
}

// Schema, Target channel and three Target messages, as the records inside a chunk.
std::string target_records() {
  const ChannelEncoding e = channel_encoding("Target", {});
  mcap::RecordBuilder schema;
  schema.u16(1);
  schema.str(e.schema_name);
  schema.str(e.schema_encoding);
  schema.str("{}");  // the schema text is not read; keep the seed small
  mcap::RecordBuilder channel;
  channel.u16(0);
  channel.u16(1);
  channel.str("/target");
  channel.str("json");
  channel.string_map({{"tether_type", "Target"}});
  std::string out = record(mcap::kSchema, schema) + record(mcap::kChannel, channel);
  for (int i = 0; i < 3; ++i) {
    Target t;
    t.present = i != 1;
    t.center = {100.0 + i, 50.0 - i};
    t.id = 7;
    const int64_t stamp = 2'000'000'000 + i * 33'000'000;
    mcap::RecordBuilder m;
    m.u16(0);
    m.u32(static_cast<uint32_t>(i));
    m.u64(static_cast<uint64_t>(stamp));
    m.u64(static_cast<uint64_t>(stamp));
    const std::string json = to_json(t, stamp).dump();
    m.bytes(json.data(), json.size());
    out += record(mcap::kMessage, m);
  }
  return out;
}

std::string chunk_of(const std::string& compression, const std::string& records) {
  std::string stored = records;
  if (compression == "zstd") {
    stored.resize(ZSTD_compressBound(records.size()));
    stored.resize(ZSTD_compress(stored.data(), stored.size(), records.data(), records.size(), 3));
  } else if (compression == "lz4") {
    stored.resize(LZ4F_compressFrameBound(records.size(), nullptr));
    stored.resize(LZ4F_compressFrame(stored.data(), stored.size(), records.data(), records.size(),
                                     nullptr));
  }
  mcap::RecordBuilder c;
  c.u64(2'000'000'000);
  c.u64(2'066'000'000);
  c.u64(records.size());
  c.u32(0);  // uncompressed CRC: not checked
  c.str(compression);
  c.u64(stored.size());
  c.bytes(stored.data(), stored.size());
  return record(mcap::kChunk, c);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_mcap_seeds FOLDER\n";
    return 2;
  }
  const fs::path dir = argv[1];
  fs::create_directories(dir);
  McapWriterOptions unchunked;
  unchunked.flush_each_message = true;
  write_all_types(dir / "all_types_jpeg.mcap", ImageFormat::Jpeg, unchunked);
  // The recorder's layout: zstd (and lz4) chunks small enough that there are several, each
  // with its message indexes, and the summary's chunk indexes.
  McapWriterOptions chunked;
  chunked.chunk_size = 512;
  write_all_types(dir / "all_types_raw.mcap", ImageFormat::Raw, chunked);
  chunked.compression = "lz4";
  write_all_types(dir / "all_types_lz4_chunks.mcap", ImageFormat::Jpeg, chunked);
  // Cut after the data section's first half: what a crash leaves (inside a chunk).
  const std::string whole = slurp(dir / "all_types_raw.mcap");
  spit(dir / "cut.mcap", whole.substr(0, whole.size() / 2));
  // A rosbag2 file (profile ros2, ros2msg schemas, cdr, the rosbag2 Metadata record).
  {
    register_framework_messages();
    McapWriterOptions o;
    o.chunk_size = 256;
    rosbag2::BagWriter bag((dir / "ros2_bag.mcap").string(), o);
    const MessageType* v = MessageRegistry::global().find("VelocityCommand");
    const MessageType* t = MessageRegistry::global().find("Target");
    for (const MessageType* m : {v, t}) {
      if (!m || !m->default_ros2_out()) continue;
      const Ros2Codec& f = *m->default_ros2_out();
      const uint16_t c = bag.add_topic(m == v ? "/cmd_vel" : "/person", f.ros_type, f.definition);
      for (int i = 0; i < 3; ++i) {
        const int64_t stamp = 3'000'000'000 + i * 50'000'000;
        Target tg;
        tg.present = true;
        tg.box = {10.0 + i, 20, 30, 60};
        const Packet p = m == v ? packet(VelocityCommand{0.1 * i, -0.2}, stamp) : packet(tg, stamp);
        bag.write(c, static_cast<uint32_t>(i), static_cast<uint64_t>(stamp),
                  f.encode(p, Ros2Header{stamp, "base_link"}, {}));
      }
    }
    bag.close();
  }
  spit(dir / "unchunked_no_crc.mcap", log_of(target_records()));
  for (const std::string c : {"", "zstd", "lz4"})
    spit(dir / ("chunk_" + (c.empty() ? std::string("none") : c) + ".mcap"),
         log_of(chunk_of(c, target_records())));
  for (const auto& e : fs::directory_iterator(dir))
    std::cout << e.path().string() << ": " << fs::file_size(e.path()) << " bytes\n";
  return 0;
}
