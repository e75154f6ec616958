// A Cyclone DDS type whose samples are already-serialized CDR bytes: the MessageRegistry's
// Ros2Codecs make and read the exact sample (encapsulation header included), so DDS only
// moves bytes. Keyless, XCDR1 only, as rmw_cyclonedds declares ROS 2 types.
#pragma once

#include <dds/dds.h>

#include <string>
#include <string_view>

struct ddsi_sertype;
struct ddsi_serdata;

namespace tether::ros2 {

/// A new sertype named `dds_type_name` ("sensor_msgs::msg::dds_::Image_"). The caller hands it
/// to dds_create_topic_sertype, which takes it over (and may swap in an equal one).
ddsi_sertype* make_raw_cdr_sertype(const std::string& dds_type_name);

/// A sample of `type` holding `bytes` (the whole sample: 4-byte header, then the CDR body).
/// dds_writecdr consumes it.
ddsi_serdata* make_raw_cdr_serdata(const ddsi_sertype* type, std::string_view bytes);
/// The same, taking over `bytes` (no copy of a large sample).
ddsi_serdata* make_raw_cdr_serdata(const ddsi_sertype* type, std::string&& bytes);

/// The bytes of a sample taken with dds_takecdr from a topic of a raw CDR sertype (empty for
/// a key-only sample: dispose or unregister).
std::string_view raw_cdr_bytes(const ddsi_serdata* d);

}  // namespace tether::ros2
