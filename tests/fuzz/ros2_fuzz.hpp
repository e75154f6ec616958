// The CDR decoders of the framework's ROS 2 forms (framework/msgs/src/ros2_*.cpp), as a
// ros2_subscriber or the rosbag2 player meets them: the input's first byte picks a form of the
// family, the rest is the sample. A decoder must give a packet or throw tether::CodecError;
// what it gives must encode again (or be refused with a CodecError). Anything else is a finding.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

#include <tether/framework_messages.hpp>

namespace tether_fuzz {

struct Ros2Form {
  const char* tether_type;
  const char* ros_type;
};

template <size_t N>
int fuzz_ros2_forms(const Ros2Form (&forms)[N], const uint8_t* data, size_t size) {
  static const std::vector<const tether::Ros2Codec*> codecs = [&] {
    tether::register_framework_messages();
    std::vector<const tether::Ros2Codec*> v;
    for (const Ros2Form& f : forms) {
      const tether::MessageType* t = tether::MessageRegistry::global().find(f.tether_type);
      const tether::Ros2Codec* c = t ? t->ros2_form(f.ros_type) : nullptr;
      if (!c || !c->decode || !c->encode) {
        std::fprintf(stderr, "no ROS 2 form %s of %s\n", f.ros_type, f.tether_type);
        std::abort();
      }
      v.push_back(c);
    }
    return v;
  }();
  if (size == 0) return 0;
  const tether::Ros2Codec* c = codecs[data[0] % N];
  const std::string_view sample(reinterpret_cast<const char*>(data + 1), size - 1);
  tether::Packet p;
  tether::Ros2Header h;
  try {
    p = c->decode(sample, &h);
  } catch (const tether::CodecError&) {
    return 0;
  }
  if (p.empty()) std::abort();
  try {
    (void)c->encode(p, h, {{"image_format", "png"}});
  } catch (const tether::CodecError&) {
  }
  return 0;
}

}  // namespace tether_fuzz
