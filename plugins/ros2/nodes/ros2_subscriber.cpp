// ros2_subscriber: a source that reads a ROS 2 topic and sends each message, decoded by the
// Ros2Codec of its type, stamped with its header.stamp (a form without a header: the DDS
// source timestamp on tether's clock, else the arrival time). A sample that does not decode
// is dropped and counted, never the end of the graph.
#include <spdlog/spdlog.h>
#include <tether/plugin.hpp>

#include "ros2_common.hpp"

namespace tether::ros2 {
namespace {

class Ros2Subscriber : public Node {
 public:
  void declare(Spec& s) override {
    ensure_messages_registered();
    s.doc("Receives a ROS 2 topic over Cyclone DDS and sends its messages (stamped with "
          "header.stamp; without a header, with the DDS source timestamp).");
    ep_.declare(s);
    s.param("type", &type_, std::string(), "ROS type of the topic, e.g. geometry_msgs/msg/Twist")
        .required();
    s.param("as", &as_, std::string(),
            "tether type to read it as, where several read one ROS type (sensor_msgs/msg/Image: "
            "Image or DepthImage); empty: the first registered (Image)");
    // A graph split across machines (docs/ros2.md): the receiving side's stream ends with the
    // sending side's, which DDS tells by its writers going away (deleted, or their lease over).
    s.param("end_with_publisher", &end_with_publisher_, false,
            "end the stream once every publisher that was matched has gone (its graph ended); "
            "false: wait for publishers until the graph is stopped");
    const std::string type = s.config<std::string>("type", "");
    const std::string as = s.config<std::string>("as", "");
    std::string tether_type = "*";
    if (!type.empty()) {
      std::vector<std::string> readers;
      for (const auto& [mt, form] : MessageRegistry::global().find_ros2(type))
        if (form->decode) readers.push_back(mt->name);
      if (readers.empty())
        throw std::invalid_argument("parameter 'type': no tether type reads '" + type +
                                    "'; the ROS types that can be subscribed: " +
                                    ros_types_known(false));
      tether_type = readers.front();
      if (!as.empty()) {
        bool ok = false;
        for (const auto& r : readers) ok |= r == as;
        if (!ok) {
          std::string list;
          for (const auto& r : readers) list += (list.empty() ? "" : ", ") + r;
          throw std::invalid_argument("parameter 'as': " + type + " is read as " + list +
                                      ", not '" + as + "'");
        }
        tether_type = as;
      }
    }
    out_ = s.output_of_type("out", tether_type, "the topic's messages, as " + tether_type);
  }

  void start(const Params&) override {
    for (const auto& [mt, f] : MessageRegistry::global().find_ros2(type_))
      if (f->decode && (as_.empty() || mt->name == as_)) {
        form_ = f;
        break;
      }
    if (!form_) throw std::runtime_error("no tether type reads " + type_);
    domain_ = Domain::get(resolve_domain(static_cast<int>(ep_.domain)));
    reader_ = domain_->create_reader(ep_.topic_name(), type_, ep_.qos_value(),
                                     ep_.owner("ros2_subscriber"));
  }

  void process(Context& ctx) override {
    if (!named_) {
      domain_->set_tether_node(reader_->gid(), ctx.node_name());
      named_ = true;
    }
    if (ctx.stopping()) {
      ctx.finish();
      return;
    }
    samples_.clear();
    // A short wait, so that a stop request is seen within 100 ms.
    reader_->take(samples_, 100'000'000);
    for (const Sample& s : samples_) {
      Ros2Header h;
      Packet p;
      try {
        p = form_->decode(s.bytes, &h);
      } catch (const std::exception& e) {  // CodecError, or anything a decoder let through
        drop(ctx, e.what(), s.bytes.size());
        continue;
      }
      if (p.empty()) {
        drop(ctx, "the decoder returned nothing", s.bytes.size());
        continue;
      }
      const int64_t stamp = message_stamp(s, h.has_stamp, h.stamp_ns);
      ctx.set_stamp(stamp);
      ctx.forward(out_, p.restamped(stamp, seq_++));
    }
    const uint64_t lost = reader_->lost();
    if (lost > lost_) {
      ctx.count("lost_samples", lost - lost_);
      lost_ = lost;
    }
    if (end_with_publisher_) {
      // Matched before, none now, and nothing taken in the round after that was seen (what
      // arrived before the writer went is taken first): the sender is gone.
      if (reader_->matched() > 0) {
        had_publisher_ = true;
        publisher_gone_ = false;
      } else if (had_publisher_ && samples_.empty() && publisher_gone_) {
        ctx.finish();
      } else if (had_publisher_) {
        publisher_gone_ = true;
      }
      if (!samples_.empty()) had_publisher_ = true;
    }
  }

  void stop() override {
    reader_.reset();
    domain_.reset();
  }

 private:
  void drop(Context& ctx, const std::string& why, size_t bytes) {
    ctx.count("dropped_samples");
    if (logged_) return;
    logged_ = true;
    spdlog::warn("node '{}' (ros2_subscriber): dropped a sample of {} bytes on {} ({}): {}; "
                 "further bad samples on this topic are counted (tether run --stats), not logged",
                 ctx.node_name(), bytes, ep_.topic_name(), type_, why);
  }

  EndpointParams ep_;
  std::string type_, as_;
  Output<Any> out_;
  const Ros2Codec* form_ = nullptr;
  std::shared_ptr<Domain> domain_;
  std::unique_ptr<Reader> reader_;
  std::vector<Sample> samples_;
  uint64_t seq_ = 0, lost_ = 0;
  bool logged_ = false, named_ = false;
  bool end_with_publisher_ = false, had_publisher_ = false, publisher_gone_ = false;
};

}  // namespace
}  // namespace tether::ros2

TETHER_PLUGIN(tether::ros2::Ros2Subscriber, "ros2_subscriber")
