// Fuzz target: the MCAP reader (plugins/record/lib/mcap_reader.cpp) as `tether log`, the
// player and `tether fit` use it: the scan, every message's payload, the decoding of each
// by its channel's tether type (packet_codec), read_channel on every topic and the fit's Target
// track reader. Documented errors (McapError, CodecError, InputError) are outcomes; anything
// else, and any allocation beyond the reader's limits, is a finding.
#include <cstdint>

#include "fuzz_support.hpp"
#include "mcap_reader.hpp"
#include "packet_codec.hpp"
#include "track_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tether::record;
  const std::string path = tether_fuzz::scratch_file("log.mcap", data, size);
  (void)mcap_magic(path);
  try {
    const McapReader reader(path);
    const McapStatus& st = reader.status();
    (void)st.describe(reader.messages().size());
    if (st.intact_messages > reader.messages().size()) __builtin_trap();
    for (const McapMessageRef& m : reader.messages()) {
      auto channel = reader.channels().find(m.channel_id);
      if (channel == reader.channels().end()) __builtin_trap();  // the scan checks this
      std::string bytes;
      try {
        bytes = reader.read_data(m);
      } catch (const McapError&) {
        continue;
      }
      const std::string type = channel_tether_type(channel->second, reader.schema_of(channel->second));
      if (type.empty() || channel->second.message_encoding != "json") continue;
      try {
        (void)decode_packet(type, bytes, static_cast<int64_t>(m.log_time));
      } catch (const CodecError&) {
      }
    }
    for (const auto& [id, channel] : reader.channels()) {
      (void)reader.messages_of(channel);
      (void)reader.intact_messages_of(channel);
      try {
        (void)read_channel(path, channel.topic);
      } catch (const McapError&) {
      }
    }
  } catch (const McapError&) {
  }
  try {
    (void)tether::fit::read_track_log(path);
  } catch (const tether::fit::InputError&) {
  }
  return 0;
}
