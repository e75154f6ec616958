// Target streams of tether's MCAP logs (written by the recorder of plugins/record).
#include <map>

#include "mcap_reader.hpp"
#include "message_codec.hpp"
#include "track_readers.hpp"

namespace tether::fit {

TrackSet read_track_log(const std::string& path, const LogOptions& options) {
  std::string topic = options.topic;
  try {
    if (topic.empty()) {
      const record::McapReader reader(path);
      std::vector<std::string> targets;
      for (const auto& [id, ch] : reader.channels()) {
        const record::McapSchema* s = reader.schema_of(ch);
        if (ch.metadata.count("tether_type") ? ch.metadata.at("tether_type") == "Target"
                                             : (s && s->name == "tether.Target"))
          targets.push_back(ch.topic);
      }
      if (targets.size() != 1) {
        std::string list;
        for (const std::string& t : targets) list += (list.empty() ? "" : ", ") + t;
        throw InputError(path, 0,
                         targets.empty()
                             ? "the log has no Target channel; record the detector's target"
                             : "the log has several Target channels (" + list +
                                   "); pick the detector's measurements with --topic");
      }
      topic = targets[0];
    }
    record::McapStatus status;
    const std::vector<record::DecodedMessage> msgs = record::read_channel(path, topic, &status);
    std::map<int, Track> by_id;
    // A miss has no id of its own: it belongs to the track being followed at that time.
    int current = 0;
    for (size_t i = 0; i < msgs.size(); ++i) {
      Target m;
      try {
        m = record::target_from_json(msgs[i].json);
      } catch (const record::CodecError& e) {
        throw InputError(path, 0, "topic '" + topic + "' message " + std::to_string(i + 1) +
                                      " (sequence " + std::to_string(msgs[i].sequence) +
                                      "): " + e.what());
      }
      if (m.present) current = m.id;
      Track& t = by_id[current];
      if (t.name.empty()) {
        t.file = path;
        t.name = path + ":" + topic + ":" + std::to_string(current);
      }
      Detection d;
      // Seconds since the first message, from integer nanoseconds: epoch stamps in seconds
      // would keep only about 0.2 us of resolution in a double.
      d.t = (msgs[i].stamp_ns - msgs[0].stamp_ns) * 1e-9;
      d.present = m.present;
      d.z = {m.center.x, m.center.y};
      d.line = static_cast<int>(i + 1);  // message number: logs have no lines
      t.steps.push_back(d);
    }
    TrackSet set;
    for (auto& [id, t] : by_id) set.tracks.push_back(std::move(t));
    return set;
  } catch (const record::McapError& e) {
    throw InputError(path, 0, e.what());
  }
}

}  // namespace tether::fit
