// mcap_recorder: writes every message arriving on its inputs to one MCAP log, with its stamp.
// One input per topic listed in `topics` (in0..inN-1, read when the graph is checked, so an
// edge to an input past the list is a graph error); without `topics`, eight inputs in0..in7
// recorded as /in0../in7. Inputs take any type with a JSON form in the MessageRegistry (the
// framework's and any plugin's own, TETHER_MESSAGE_CODECS). A channel is created when its
// first message arrives (its type is known only then). Each message is flushed to the OS at
// once, so a kill or crash keeps everything written before; stop() (normal end, SIGINT, or a
// failure elsewhere) adds the summary and footer.
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <tether/plugin.hpp>

#include "mcap_writer.hpp"
#include "packet_codec.hpp"

namespace tether::record {

class McapRecorder : public Node {
 public:
  /// Inputs when no `topics` are configured (what `tether inspect` shows).
  static constexpr int kDefaultInputs = 8;

  void declare(Spec& s) override {
    s.doc("Records its inputs (any recordable type) to an MCAP log readable by Foxglove.");
    s.own_thread();  // waits on the disk (a write and a flush per message)
    // The inputs follow the configured topics: one per listed topic.
    topics_ = parse_topics(s.config<std::string>("topics", ""));
    const int inputs = topics_.empty() ? kDefaultInputs : static_cast<int>(topics_.size());
    for (int i = 0; i < inputs; ++i)
      in_.push_back(s.input<Any>("in" + std::to_string(i),
                                 topics_.empty()
                                     ? "stream to record, as topic number " + std::to_string(i) +
                                           " of `topics`"
                                     : "stream recorded as topic '" + topic(i) + "'")
                        .optional());
    s.sync(SyncPolicy::Any);
    s.param("path", &path_, "", "log file to write (.mcap); overwritten, folders created")
        .required();
    s.param("topics", &topics_text_, "",
            "comma-separated topic names for in0, in1, ..., one input each (an empty entry: "
            "/inN; none: eight inputs recorded as /in0../in7)");
    s.param("image_format", &image_format_, "jpeg",
            "how images are stored: jpeg, png (lossless) or raw")
        .choices({"jpeg", "png", "raw"});
    s.param("jpeg_quality", &jpeg_quality_, 90, "JPEG quality").range(1, 100);
    s.param("png_level", &png_level_, 1, "PNG zlib level (0 none, 9 smallest)")
        .range(0, 9);
    s.param("flush", &flush_, true,
            "flush each message to the OS (survives kill -9); false: buffered, faster");
  }

  void start(const Params&) override {
    // The encoders' settings, by name (the image codec reads these three; others ignore them).
    options_ = {{"image_format", image_format_},
                {"jpeg_quality", std::to_string(jpeg_quality_)},
                {"png_level", std::to_string(png_level_)}};
    McapWriterOptions o;
    o.flush_each_message = flush_;
    channel_.assign(in_.size(), -1);
    const std::filesystem::path path = path_;
    std::error_code ec;  // a folder that cannot be made is reported by the writer's open
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
    writer_ = std::make_unique<McapWriter>(path.string(), o);
  }

  void process(Context& ctx) override {
    for (int i = 0; i < static_cast<int>(in_.size()); ++i) {
      const Packet& pkt = ctx.packet(in_[i]);
      if (pkt.empty()) continue;
      if (pkt.stamp_ns < 0)
        throw std::runtime_error("input in" + std::to_string(i) + ": stamp " +
                                 std::to_string(pkt.stamp_ns) +
                                 " ns is negative; MCAP log times are unsigned");
      std::string data;
      try {
        if (channel_[i] < 0) open_channel(i, pkt.type());
        data = encode_packet(pkt, options_);
      } catch (const CodecError& e) {
        throw std::runtime_error("input in" + std::to_string(i) + " (topic '" + topic(i) +
                                 "'): " + e.what());
      }
      const auto t = static_cast<uint64_t>(pkt.stamp_ns);
      writer_->write_message(static_cast<uint16_t>(channel_[i]),
                             static_cast<uint32_t>(pkt.seq), t, t, data);
    }
  }

  void stop() override {
    if (writer_) writer_->close();
  }

  uint64_t messages_written() const { return writer_ ? writer_->message_count() : 0; }

 private:
  static std::vector<std::string> parse_topics(const std::string& list) {
    std::vector<std::string> out;
    if (list.find_first_not_of(" \t") == std::string::npos) return out;  // none listed
    std::stringstream ss(list);
    std::string item;
    std::set<std::string> seen;
    while (std::getline(ss, item, ',')) {
      const auto b = item.find_first_not_of(" \t");
      const auto e = item.find_last_not_of(" \t");
      item = b == std::string::npos ? "" : item.substr(b, e - b + 1);
      if (!item.empty() && !seen.insert(item).second)
        throw std::invalid_argument("param 'topics': topic '" + item +
                                    "' is named twice; give each input its own topic");
      out.push_back(item);
    }
    return out;
  }

  std::string topic(int i) const {
    if (i < static_cast<int>(topics_.size()) && !topics_[i].empty()) return topics_[i];
    return "/in" + std::to_string(i);
  }

  void open_channel(int i, const std::string& type) {
    const ChannelEncoding e = channel_encoding(type, options_);
    const uint16_t schema = writer_->add_schema(e.schema_name, e.schema_encoding, e.schema_text);
    std::map<std::string, std::string> meta{{"tether_type", type},
                                            {"tether_input", "in" + std::to_string(i)}};
    if (type == "Image") meta["tether_image_format"] = image_format_;
    channel_[i] = writer_->add_channel(schema, topic(i), e.message_encoding, meta);
  }

  std::vector<Input<Any>> in_;
  std::vector<int> channel_;
  std::string path_, topics_text_, image_format_;
  bool flush_ = true;
  std::vector<std::string> topics_;
  int jpeg_quality_ = 90, png_level_ = 1;
  CodecOptions options_;
  std::unique_ptr<McapWriter> writer_;
};

}  // namespace tether::record

TETHER_PLUGIN(tether::record::McapRecorder, "mcap_recorder")
