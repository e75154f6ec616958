// ros2_publisher: sends what arrives on `in` as a ROS 2 topic, in the CDR its type's Ros2Codec
// makes (header.stamp = the packet's capture stamp, header.frame_id = `frame_id`), with the
// codec options of its parameters (absent, image_format, jpeg_quality, png_level,
// child_frame_id).
#include <spdlog/spdlog.h>
#include <tether/plugin.hpp>

#include <chrono>
#include <thread>

#include "ros2_common.hpp"

namespace tether::ros2 {
namespace {

class Ros2Publisher : public Node {
 public:
  void declare(Spec& s) override {
    ensure_messages_registered();
    s.doc("Publishes its input on a ROS 2 topic over Cyclone DDS (rt/<topic>, XCDR1), "
          "as rmw_cyclonedds does.");
    in_ = s.input<Any>("in", "messages to publish: any type with a ROS 2 form");
    ep_.declare(s);
    s.param("type", &type_, std::string(),
            "ROS type to send as, for a tether type with several (VelocityCommand: "
            "geometry_msgs/msg/Twist or TwistStamped); empty: the type's default");
    s.param("frame_id", &frame_id_, std::string(), "header.frame_id of the messages sent");
    // What the codecs take (CodecOptions keys of framework/msgs/src/ros2_*.cpp).
    s.param("absent", &absent_, std::string("empty"),
            "a Target that is not present (vision_msgs/msg/Detection2D): empty sends a "
            "detection with an empty results list, skip sends nothing")
        .choices({"empty", "skip"});
    s.param("image_format", &image_format_, std::string("jpeg"),
            "sensor_msgs/msg/CompressedImage (type:): jpeg or png; a raw "
            "sensor_msgs/msg/Image is sent as it is")
        .choices({"jpeg", "png"});
    s.param("jpeg_quality", &jpeg_quality_, 90, "JPEG quality of a CompressedImage (1..100)")
        .range(1, 100);
    s.param("png_level", &png_level_, 1, "PNG zlib level of a CompressedImage (0..9)").range(0, 9);
    s.param("child_frame_id", &child_frame_id_, std::string("base_link"),
            "nav_msgs/msg/Odometry: child_frame_id, the frame its twist is in");
    s.param("wait_for_subscriber", &wait_s_, 0.0,
            "seconds to wait at start (or at the first message) for a subscriber to match, so "
            "that a receiver already running gets the first messages; 0: do not wait")
        .range(0, 600);
    const std::string type = s.config<std::string>("type", "");
    if (!type.empty() && dds_type_name(type).empty())
      throw std::invalid_argument("parameter 'type': '" + type +
                                  "' is not a ROS type name such as sensor_msgs/msg/Image");
    s.check_input_types([type](const std::vector<std::string>& types) -> std::string {
      const std::string& t = types.empty() ? std::string() : types[0];
      if (t.empty() || t == "*") return "";  // unconnected (reported elsewhere) or known at run time
      const MessageType* mt = MessageRegistry::global().find(t);
      const Ros2Codec* form = nullptr;
      if (mt) form = type.empty() ? mt->default_ros2_out() : mt->ros2_form(type);
      if (mt && form && form->encode) return "";
      if (mt && !type.empty()) {
        std::string forms;
        for (const auto& f : mt->ros2)
          if (f.encode) forms += (forms.empty() ? "" : ", ") + f.ros_type;
        return "parameter 'type': input 'in' gets " + t + ", which is not sent as " + type +
               (forms.empty() ? std::string(" (it has no ROS 2 form)")
                              : "; " + t + " is sent as: " + forms);
      }
      return "input 'in' gets " + t + ", which has no ROS 2 form; the types that can be " +
             "published: " + types_with_ros2(true);
    });
  }

  void start(const Params&) override {
    options_ = {{"absent", absent_},
                {"image_format", image_format_},
                {"jpeg_quality", std::to_string(jpeg_quality_)},
                {"png_level", std::to_string(png_level_)},
                {"child_frame_id", child_frame_id_}};
    domain_ = Domain::get(resolve_domain(static_cast<int>(ep_.domain)));
    const Qos q = ep_.qos_value();
    block_ = q.keep_all && q.reliable;
    if (!type_.empty()) {
      // The ROS type is known: the writer exists before the first message, so subscribers
      // match while the graph starts.
      writer_ = domain_->create_writer(ep_.topic_name(), type_, ep_.qos_value(),
                                       ep_.owner("ros2_publisher"));
      ros_type_ = type_;
      wait_for_match();
    }
  }

  void process(Context& ctx) override {
    if (writer_ && !named_) {
      domain_->set_tether_node(writer_->gid(), ctx.node_name());
      named_ = true;
    }
    const Packet& p = ctx.packet(in_);
    if (p.empty()) return;
    const MessageType* mt = MessageRegistry::global().find(p.type());
    const Ros2Codec* form = nullptr;
    if (mt) form = type_.empty() ? mt->default_ros2_out() : mt->ros2_form(type_);
    if (!form || !form->encode) {
      drop(ctx, std::string("a ") + p.type() + " has no ROS 2 form" +
                    (type_.empty() ? "" : " " + type_));
      return;
    }
    if (!writer_) {
      writer_ = domain_->create_writer(ep_.topic_name(), form->ros_type, ep_.qos_value(),
                                       ep_.owner(ctx.node_name()));
      named_ = true;
      wait_for_match();
      ros_type_ = form->ros_type;
    } else if (!ros_type_.empty() && form->ros_type != ros_type_) {
      drop(ctx, std::string("a ") + p.type() + " is sent as " + form->ros_type + ", but the topic carries " +
                    ros_type_);
      return;
    }
    std::string sample;
    try {
      sample = form->encode(p, Ros2Header{p.stamp_ns, frame_id_}, options_);
    } catch (const std::exception& e) {
      drop(ctx, std::string("could not encode a ") + p.type() + ": " + e.what());
      return;
    }
    // The form sends nothing for this message (a Target not present with absent: skip): no
    // sample, not an empty one, which no ROS node could read.
    if (sample.empty()) {
      ctx.count("skipped_messages");
      return;
    }
    if (!writer_->write(std::move(sample))) {
      drop(ctx, "DDS refused the sample: " + writer_->error());
      return;
    }
    ctx.count("sent");
  }

  void stop() override {
    // history keep_all (a block edge): a reader holding `depth` unread samples takes no
    // more until its node takes some, so what it has not acknowledged yet is sent before the
    // writer goes (a deleted writer's unacknowledged samples are lost; Cyclone lingers 1 s).
    if (writer_ && block_ && !writer_->wait_for_acks(30'000'000'000LL))
      spdlog::warn("ros2_publisher on {}: a reader did not acknowledge the last samples within "
                   "30 s; they may be lost",
                   ep_.topic_name());
    writer_.reset();
    domain_.reset();
  }

 private:
  void wait_for_match() {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s_);
    while (wait_s_ > 0 && writer_->matched() == 0 && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  void drop(Context& ctx, const std::string& why) {
    ctx.count("dropped_messages");
    if (logged_) return;
    logged_ = true;
    spdlog::warn("node '{}' (ros2_publisher): dropped a message for {}: {}; further drops are "
                 "counted (tether run --stats), not logged",
                 ctx.node_name(), ep_.topic_name(), why);
  }

  Input<Any> in_;
  EndpointParams ep_;
  std::string type_, frame_id_, ros_type_;
  std::string absent_, image_format_, child_frame_id_;
  int64_t jpeg_quality_ = 90, png_level_ = 1;
  CodecOptions options_;
  double wait_s_ = 0;
  std::shared_ptr<Domain> domain_;
  std::unique_ptr<Writer> writer_;
  bool logged_ = false, named_ = false;
  bool block_ = false;  ///< reliable keep_all: nothing is dropped, so wait for acks at stop
};

}  // namespace
}  // namespace tether::ros2

TETHER_PLUGIN(tether::ros2::Ros2Publisher, "ros2_publisher")
