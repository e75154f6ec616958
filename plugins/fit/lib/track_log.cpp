// Target streams of tether's MCAP logs (written by the recorder of plugins/record).
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include <tether/json_messages.hpp>

#include "log_integrity.hpp"
#include "mcap_reader.hpp"
#include "track_readers.hpp"

namespace tether::fit {

TrackSet read_track_log(const std::string& path, const LogOptions& options,
                        std::vector<std::string>* notes) {
  std::string topic = options.topic;
  try {
    const record::McapReader reader(path);
    // Damaged logs are refused here, before anything is taken from them.
    const std::string note = log_integrity_note(path, reader);
    const std::string status =
        reader.status().complete ? "" : "; " + reader.status().describe(reader.messages().size());
    if (topic.empty()) {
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
                             ? "the log has no Target channel; record the detector's target" +
                                   status
                             : "the log has several Target channels (" + list +
                                   "); pick the detector's measurements with --topic");
      }
      topic = targets[0];
    }
    const record::McapChannel* channel = reader.find_topic(topic);
    if (!channel) {
      std::string topics;
      for (const auto& [id, c] : reader.channels())
        topics += (topics.empty() ? "" : ", ") + c.topic;
      throw InputError(path, 0, "log '" + path + "' has no topic '" + topic + "'; its topics: " +
                                    (topics.empty() ? "(none)" : topics) + status);
    }
    if (channel->message_encoding != "json")
      throw InputError(path, 0, "topic '" + topic + "' is encoded as '" +
                                    channel->message_encoding + "', not json");
    const std::vector<record::McapMessageRef> refs = reader.intact_messages_of(*channel);
    std::map<int, Track> by_id;
    // A miss has no id of its own: it belongs to the track being followed at that time.
    int current = 0;
    for (size_t i = 0; i < refs.size(); ++i) {
      auto where = [&] {
        return "topic '" + topic + "' message " + std::to_string(i + 1) + " (sequence " +
               std::to_string(refs[i].sequence) + ", byte " +
               std::to_string(refs[i].data_offset) + ")";
      };
      Target m;
      try {
        m = msgs::target_from_json(nlohmann::json::parse(reader.read_data(refs[i])));
      } catch (const nlohmann::json::exception& e) {
        throw InputError(path, 0, where() + " is not valid JSON: " + e.what());
      } catch (const CodecError& e) {
        throw InputError(path, 0, where() + ": " + e.what());
      }
      if (m.present && !(std::abs(m.center.x) <= kMaxFitMagnitude &&
                         std::abs(m.center.y) <= kMaxFitMagnitude))
        throw InputError(path, 0, where() + ": center (" + std::to_string(m.center.x) + ", " +
                                      std::to_string(m.center.y) +
                                      ") is not a finite position up to 1e50 in magnitude");
      if (m.present) current = m.id;
      Track& t = by_id[current];
      if (t.name.empty()) {
        t.file = path;
        t.name = path + ":" + topic + ":" + std::to_string(current);
      }
      Detection d;
      // Seconds since the first message, from integer nanoseconds: epoch stamps in seconds
      // would keep only about 0.2 us of resolution in a double. refs are in log-time order, so
      // the unsigned difference is exact (a signed one overflows past 2^63 ns).
      d.t = static_cast<double>(refs[i].log_time - refs[0].log_time) * 1e-9;
      d.present = m.present;
      d.z = {m.center.x, m.center.y};
      d.line = static_cast<int>(i + 1);  // message number: logs have no lines
      t.steps.push_back(d);
    }
    if (notes && !note.empty()) notes->push_back(note);
    TrackSet set;
    for (auto& [id, t] : by_id) set.tracks.push_back(std::move(t));
    return set;
  } catch (const record::McapError& e) {
    throw InputError(path, 0, e.what());
  }
}

}  // namespace tether::fit
