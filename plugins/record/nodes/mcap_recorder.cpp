// mcap_recorder: writes every message arriving on its inputs to one MCAP log, with its stamp.
// One input per topic listed in `topics` (in0..inN-1 in the list's order, read when the graph
// is checked, so an edge to an input past the list is a graph error); without `topics`, eight
// inputs in0..in7 recorded as /in0../in7. A channel is created when its first message arrives.
//
// profile tether (default): JSON messages with the types' JSON schemas, as Foxglove reads them;
// inputs take any type with a JSON form in the MessageRegistry (the framework's and any
// plugin's own, TETHER_MESSAGE_CODECS).
// profile ros2: what `ros2 bag record -s mcap` writes (rosbag2.hpp): CDR messages, ros2msg
// schemas, a bag folder when `path` has no .mcap extension; inputs take the types with a ROS 2
// form, and any other is a graph error naming the input and the type.
//
// The log is chunked (chunk_size, compression) and indexed; every finished chunk is handed to
// the OS at once, so a kill loses at most the open chunk: at most chunk_seconds of log time, and
// in real-time runs at most chunk_seconds of wall time too (a flusher thread finishes a chunk
// that has waited that long, so a stream that stops, or a source that hangs, loses nothing).
// flush: true writes unchunked records, each flushed, so a kill loses nothing. stop() (normal
// end, SIGINT, or a failure elsewhere) adds the summary and footer (and metadata.yaml).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <vector>

#include <tether/framework_messages.hpp>
#include <tether/plugin.hpp>

#include "mcap_writer.hpp"
#include "packet_codec.hpp"
#include "rosbag2.hpp"

namespace tether::record {

class McapRecorder : public Node {
 public:
  /// Inputs when no `topics` are configured (what `tether inspect` shows).
  static constexpr int kDefaultInputs = 8;

  void declare(Spec& s) override {
    s.doc("Records its inputs to a chunked, indexed MCAP log (Foxglove JSON, or a rosbag2 bag "
          "with profile: ros2).");
    s.own_thread();  // waits on the disk
    // The inputs follow the configured topics: one per listed topic.
    topics_ = check_topics(s.config<std::vector<std::string>>("topics", {}));
    warn_comma_form(s.configured("topics"));
    const int inputs = topics_.empty() ? kDefaultInputs : static_cast<int>(topics_.size());
    for (int i = 0; i < inputs; ++i)
      in_.push_back(s.input<Any>("in" + std::to_string(i),
                                 topics_.empty()
                                     ? "stream to record, as topic number " + std::to_string(i) +
                                           " of `topics`"
                                     : "stream recorded as topic '" + topic(i) + "'")
                        .optional());
    s.sync(SyncPolicy::Any);
    s.param("path", &path_, "",
            "log to write: a .mcap file; with profile ros2 a path without .mcap is a bag folder "
            "(DIR/metadata.yaml + DIR/DIR_0.mcap). Overwritten, folders created")
        .required();
    s.param("topics", &topic_list_, std::vector<std::string>{},
            "topic names for in0, in1, ..., one input each, e.g. [/camera/image_raw, /person] "
            "(an empty entry: /inN; none: eight inputs recorded as /in0../in7)");
    s.param("profile", &profile_, "tether",
            "tether: JSON messages Foxglove reads; ros2: a rosbag2 bag (CDR) for ros2 bag play")
        .choices({"tether", "ros2"});
    s.param("compression", &compression_, "zstd", "chunk compression")
        .choices({"zstd", "lz4", "none"});
    s.param("chunk_size", &chunk_size_, 768 * 1024,
            "uncompressed bytes per chunk; a kill loses the open chunk")
        .range(1024, 1 << 30);
    s.param("chunk_seconds", &chunk_seconds_, 1.0,
            "a chunk also ends once its messages span this much log time, or (real-time runs) "
            "once it has waited this long for more (0: neither)")
        .range(0, 3600);
    s.param("flush", &flush_, false,
            "unchunked, each message flushed to the OS (a kill loses nothing; for small logs)");
    s.param("image_format", &image_format_, "jpeg",
            "profile tether: how images are stored: jpeg, png (lossless) or raw")
        .choices({"jpeg", "png", "raw"});
    s.param("jpeg_quality", &jpeg_quality_, 90, "JPEG quality").range(1, 100);
    s.param("png_level", &png_level_, 1, "PNG zlib level (0 none, 9 smallest)")
        .range(0, 9);
    s.param("ros_types", &ros_types_, std::vector<std::string>{},
            "profile ros2: the ROS type per input where a tether type has several "
            "(e.g. ['', geometry_msgs/msg/TwistStamped]); empty entries: the type's default");
    s.param("frame_id", &frame_id_, "", "profile ros2: header.frame_id of stamped messages");
    s.param("qos", &qos_, "default",
            "profile ros2: the offered QoS recorded for ros2 bag play (default: reliable, "
            "keep-last 10; sensor_data: best effort, keep-last 5)")
        .choices({"default", "sensor_data"});
    s.param("ros_distro", &ros_distro_, "jazzy", "profile ros2: ros_distro written to the bag");

    // Under profile ros2 each connected input must carry a type with a ROS 2 form.
    if (s.config<std::string>("profile", "tether") == "ros2") {
      const std::vector<std::string> ros_types = s.config<std::vector<std::string>>("ros_types", {});
      const std::vector<std::string> names = topics_for_check();
      s.check_input_types([ros_types, names](const std::vector<std::string>& types) {
        for (size_t i = 0; i < types.size(); ++i) {
          if (types[i].empty() || types[i] == "*") continue;
          const std::string wanted = i < ros_types.size() ? ros_types[i] : "";
          std::string problem;
          ros2_form(types[i], wanted, &problem);
          if (!problem.empty())
            return "input in" + std::to_string(i) + " (topic '" + names[i] + "'): " + problem;
        }
        return std::string();
      });
    }
  }

  void start(const Params&) override {
    register_framework_messages();
    stopping_ = false;
    ros2_ = profile_ == "ros2";
    // The encoders' settings, by name (the image codec reads these three; others ignore them).
    options_ = {{"image_format", image_format_},
                {"jpeg_quality", std::to_string(jpeg_quality_)},
                {"png_level", std::to_string(png_level_)}};
    McapWriterOptions o;
    o.flush_each_message = flush_;
    o.compression = compression_;
    o.chunk_size = static_cast<uint64_t>(chunk_size_);
    o.chunk_duration_ns = static_cast<uint64_t>(chunk_seconds_ * 1e9);
    channel_.assign(in_.size(), -1);
    forms_.assign(in_.size(), nullptr);
    if (ros2_) {
      bag_ = std::make_unique<rosbag2::BagWriter>(path_, o, ros_distro_);
      writer_ = &bag_->mcap();
      return;
    }
    const std::filesystem::path path = path_;
    std::error_code ec;  // a folder that cannot be made is reported by the writer's open
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
    own_writer_ = std::make_unique<McapWriter>(path.string(), o);
    writer_ = own_writer_.get();
  }

  void process(Context& ctx) override {
    if (!flusher_.joinable() && !flush_ && chunk_seconds_ > 0 && !ctx.deterministic())
      flusher_ = std::thread([this] { flush_idle_chunks(); });
    std::lock_guard<std::mutex> lock(write_mutex_);
    if (!flusher_error_.empty()) throw std::runtime_error(flusher_error_);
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
        data = ros2_ ? forms_[i]->encode(pkt, Ros2Header{pkt.stamp_ns, frame_id_}, options_)
                     : encode_packet(pkt, options_);
      } catch (const CodecError& e) {
        throw std::runtime_error("input in" + std::to_string(i) + " (topic '" + topic(i) +
                                 "'): " + e.what());
      }
      // A form that sends nothing for this message (Detection2D of an absent Target under
      // absent: skip) gives no bytes: no empty record, which no reader could decode.
      if (data.empty()) {
        ctx.count("skipped_messages");
        continue;
      }
      const auto t = static_cast<uint64_t>(pkt.stamp_ns);
      writer_->write_message(static_cast<uint16_t>(channel_[i]),
                             static_cast<uint32_t>(pkt.seq), t, t, data);
      if (writer_->messages_on_disk() == writer_->message_count()) chunk_since_ns_ = -1;
      else if (chunk_since_ns_ < 0) chunk_since_ns_ = now_ns();
    }
  }

  void stop() override {
    {
      std::lock_guard<std::mutex> lock(write_mutex_);
      stopping_ = true;
    }
    idle_.notify_all();
    if (flusher_.joinable()) flusher_.join();
    if (bag_) bag_->close();
    if (own_writer_) own_writer_->close();
  }

  ~McapRecorder() override {
    {
      std::lock_guard<std::mutex> lock(write_mutex_);
      stopping_ = true;
    }
    idle_.notify_all();
    if (flusher_.joinable()) flusher_.join();
  }

  uint64_t messages_written() const { return writer_ ? writer_->message_count() : 0; }

 private:
  static std::vector<std::string> check_topics(std::vector<std::string> list) {
    std::set<std::string> seen;
    for (const std::string& t : list)
      if (!t.empty() && !seen.insert(t).second)
        throw std::invalid_argument("param 'topics': topic '" + t +
                                    "' is named twice; give each input its own topic");
    return list;
  }

  // The older `topics: "/a,/b"` still reads; say once per process how to write it now.
  static void warn_comma_form(const ConfigValue* v) {
    static std::atomic<bool> warned{false};
    if (!v || !v->is_scalar() || v->text().find(',') == std::string::npos) return;
    if (warned.exchange(true)) return;
    spdlog::warn("mcap_recorder: param 'topics' as a comma-separated string (\"{}\") is "
                 "deprecated; write a list: topics: [{}]",
                 v->text(), v->text());
  }

  std::vector<std::string> topics_for_check() const {
    std::vector<std::string> names;
    for (int i = 0; i < static_cast<int>(in_.size()); ++i) names.push_back(topic(i));
    return names;
  }

  // The ROS 2 form a tether type is recorded as (`wanted`: a ROS type named by ros_types), or
  // null with `problem` saying why none fits.
  static const Ros2Codec* ros2_form(const std::string& type, const std::string& wanted,
                                    std::string* problem) {
    register_framework_messages();
    const MessageType* t = MessageRegistry::global().find(type);
    std::string mapped;
    for (const std::string& n : MessageRegistry::global().ros2_types())
      mapped += (mapped.empty() ? "" : ", ") + n;
    if (!t || !t->default_ros2_out()) {
      *problem = type + " has no ROS 2 mapping, so profile ros2 cannot record it (types that "
                 "have one: " + (mapped.empty() ? "none registered" : mapped) +
                 "); record it with another mcap_recorder (profile: tether), or leave it out";
      return nullptr;
    }
    if (wanted.empty()) return t->default_ros2_out();
    const Ros2Codec* f = t->ros2_form(wanted);
    if (f && f->encode) return f;
    std::string forms;
    for (const Ros2Codec& c : t->ros2)
      if (c.encode) forms += (forms.empty() ? "" : ", ") + c.ros_type;
    *problem = "param 'ros_types' names " + wanted + ", but " + type + " is written as " + forms;
    return nullptr;
  }

  // Real-time runs: finishes the open chunk once it has waited chunk_seconds of wall time.
  void flush_idle_chunks() {
    const auto period = std::chrono::duration<double>(std::min(chunk_seconds_, 1.0) / 4);
    std::unique_lock<std::mutex> lock(write_mutex_);
    while (!stopping_) {
      idle_.wait_for(lock, period);
      if (stopping_ || chunk_since_ns_ < 0) continue;
      if (now_ns() - chunk_since_ns_ < static_cast<int64_t>(chunk_seconds_ * 1e9)) continue;
      try {
        writer_->flush();
        chunk_since_ns_ = -1;
      } catch (const std::exception& e) {  // a full disk: the next message ends the run with it
        flusher_error_ = e.what();
        return;
      }
    }
  }

  std::string topic(int i) const {
    if (i < static_cast<int>(topics_.size()) && !topics_[i].empty()) return topics_[i];
    return "/in" + std::to_string(i);
  }

  void open_channel(int i, const std::string& type) {
    if (ros2_) {
      std::string problem;
      const Ros2Codec* f =
          ros2_form(type, i < static_cast<int>(ros_types_.size()) ? ros_types_[i] : "", &problem);
      if (!f) throw CodecError(problem);
      forms_[i] = f;
      rosbag2::Qos q;
      if (qos_ == "sensor_data") q = {false, false, 5};
      channel_[i] = bag_->add_topic(topic(i), f->ros_type, f->definition, q);
      return;
    }
    const ChannelEncoding e = channel_encoding(type, options_);
    const uint16_t schema = writer_->add_schema(e.schema_name, e.schema_encoding, e.schema_text);
    std::map<std::string, std::string> meta{{"tether_type", type},
                                            {"tether_input", "in" + std::to_string(i)}};
    if (type == "Image") meta["tether_image_format"] = image_format_;
    channel_[i] = writer_->add_channel(schema, topic(i), e.message_encoding, meta);
  }

  std::vector<Input<Any>> in_;
  std::vector<int> channel_;
  std::vector<const Ros2Codec*> forms_;
  std::string path_, image_format_, profile_, compression_, frame_id_, qos_, ros_distro_;
  std::vector<std::string> topic_list_, ros_types_;
  bool flush_ = false, ros2_ = false;
  int chunk_size_ = 768 * 1024;
  double chunk_seconds_ = 1.0;
  std::vector<std::string> topics_;
  int jpeg_quality_ = 90, png_level_ = 1;
  CodecOptions options_;
  std::unique_ptr<McapWriter> own_writer_;
  std::unique_ptr<rosbag2::BagWriter> bag_;
  McapWriter* writer_ = nullptr;
  // The flusher thread and what it shares with process() (under write_mutex_).
  std::thread flusher_;
  std::mutex write_mutex_;
  std::condition_variable idle_;
  bool stopping_ = false;
  int64_t chunk_since_ns_ = -1;  ///< steady time the open chunk got its first message; -1: none
  std::string flusher_error_;
};

}  // namespace tether::record

TETHER_PLUGIN(tether::record::McapRecorder, "mcap_recorder")
