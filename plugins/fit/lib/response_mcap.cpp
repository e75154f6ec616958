// Command/response channels of tether's MCAP logs for `tether fit gains`: a command stream
// and a response stream, picked by their tether types or named with --command/--response, and
// aligned as the plant saw them (each command held until the next one).
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "log_integrity.hpp"
#include "mcap_reader.hpp"
#include "packet_codec.hpp"
#include "response_log.hpp"
#include "track_data.hpp"

namespace tether::fit {
namespace {

namespace rec = tether::record;
using nlohmann::json;

const char* const kSelectHint =
    "--command TOPIC[:FIELD] --response TOPIC[:FIELD] --channel pan|tilt|rotation|speed";

std::string type_of(const rec::McapReader& r, const rec::McapChannel& c) {
  return rec::channel_tether_type(c, r.schema_of(c));
}

// "a (VelocityCommand), b (schema acme.HeadState)": what users can pick from.
std::string topic_list(const rec::McapReader& r) {
  std::string list;
  for (const auto& [id, c] : r.channels()) {
    const std::string type = type_of(r, c);
    const rec::McapSchema* s = r.schema_of(c);
    list += (list.empty() ? "" : ", ") + c.topic + " (" +
            (!type.empty() ? type : s ? "schema " + s->name : "no schema") + ")";
  }
  return list.empty() ? "(none)" : list;
}

// Follows a dotted path ("pose.position.x"; numbers index arrays); null where it ends.
const json* find_field(const json& j, const std::string& path) {
  const json* at = &j;
  size_t begin = 0;
  while (begin <= path.size()) {
    const size_t end = std::min(path.find('.', begin), path.size());
    const std::string key = path.substr(begin, end - begin);
    if (at->is_object()) {
      auto it = at->find(key);
      if (it == at->end()) return nullptr;
      at = &*it;
    } else if (at->is_array() && !key.empty() && key.size() < 10 &&
               key.find_first_not_of("0123456789") == std::string::npos) {
      const size_t i = std::stoul(key);
      if (i >= at->size()) return nullptr;
      at = &(*at)[i];
    } else {
      return nullptr;
    }
    begin = end + 1;
  }
  return at;
}

void numeric_fields(const json& j, const std::string& prefix, std::vector<std::string>* out) {
  if (j.is_number()) {
    out->push_back(prefix);
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      numeric_fields(*it, prefix.empty() ? it.key() : prefix + "." + it.key(), out);
  } else if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i)
      numeric_fields(j[i], (prefix.empty() ? "" : prefix + ".") + std::to_string(i), out);
  }
}

// The numeric fields of a message, as FIELD paths (images would list pixels: cut short).
std::string field_list(const json& j) {
  std::vector<std::string> f;
  numeric_fields(j, "", &f);
  if (f.empty()) return "(no numeric fields)";
  std::string list;
  for (size_t i = 0; i < f.size() && i < 40; ++i) list += (i ? ", " : "") + f[i];
  if (f.size() > 40) list += ", ... (" + std::to_string(f.size()) + " in all)";
  return list;
}

// The field a channel reads from a message of a tether type (keys of framework/msgs/src/json_messages.cpp).
// A head command's angle fields are targets, not measurements: no default for a response.
std::string default_field(const std::string& type, Channel c, bool command) {
  if (type == "VelocityCommand") {
    if (c == Channel::Rotation) return "angular";
    if (c == Channel::Speed) return "linear";
  } else if (type == "OdometryPose") {
    if (c == Channel::Rotation) return "angular_velocity.z";
    if (c == Channel::Speed) return "linear_velocity.x";
  } else if (type == "PanTiltCommand" && command) {
    if (c == Channel::Pan) return "pan_rate";
    if (c == Channel::Tilt) return "tilt_rate";
  }
  return "";
}

// One stream of numbers: a topic's messages in log-time order, one field each.
struct Stream {
  std::string topic, field;
  std::vector<int64_t> stamp;  // ns
  std::vector<double> value;

  std::string name() const { return topic + ":" + field; }
};

struct Reading {
  const std::string& path;
  const rec::McapReader& reader;
  bool explicit_selection;

  // "--response topic 'x'" when the user named it, "response topic 'x'" when it was detected.
  std::string what(bool command, const std::string& topic) const {
    return std::string(explicit_selection ? "--" : "") + (command ? "command" : "response") +
           " topic '" + topic + "'";
  }

  // How to pick another field: the option when the user named the topic, else all of them.
  std::string pick(bool command, const std::string& topic) const {
    return explicit_selection
               ? std::string("give ") + (command ? "--command " : "--response ") + topic +
                     ":FIELD with one of them"
               : std::string("name the streams and fields with ") + kSelectHint;
  }

  std::string truncation() const {
    const rec::McapStatus& s = reader.status();
    return s.complete ? "" : "; " + s.describe(reader.messages().size());
  }

  // `field` empty: the default of the channel for the topic's type.
  Stream read(bool command, const std::string& topic, std::string field, Channel ch) const {
    const rec::McapChannel* c = reader.find_topic(topic);
    if (!c)
      throw InputError(path, 0, what(command, topic) + " is not in the log; its topics: " +
                                    topic_list(reader) + "; give " +
                                    (command ? "--command" : "--response") +
                                    " TOPIC[:FIELD] with one of them" + truncation());
    if (c->message_encoding != "json")
      throw InputError(path, 0, what(command, topic) + " is encoded as '" + c->message_encoding +
                                    "'; fit gains reads JSON channels (tether's recorder)");
    const std::vector<rec::McapMessageRef> refs = reader.intact_messages_of(*c);
    if (refs.empty())
      throw InputError(path, 0, what(command, topic) + " has no messages" + truncation());
    Stream s;
    s.topic = topic;
    for (size_t i = 0; i < refs.size(); ++i) {
      auto where = [&] {
        return what(command, topic) + " message " + std::to_string(i + 1) + " (sequence " +
               std::to_string(refs[i].sequence) + ")";
      };
      json j;
      try {
        j = json::parse(reader.read_data(refs[i]));
      } catch (const json::exception& e) {
        throw InputError(path, 0, where() + " is not valid JSON: " + e.what());
      }
      if (i == 0) {
        const std::string type = type_of(reader, *c);
        if (field.empty()) field = default_field(type, ch, command);
        if (field.empty())
          throw InputError(path, 0, what(command, topic) + " (" +
                                        (type.empty() ? "no tether type" : type) +
                                        ") has no default field for " + channel_name(ch) +
                                        "; fields of its first message: " + field_list(j) + "; " +
                                        pick(command, topic));
        if (!find_field(j, field))
          throw InputError(path, 0, what(command, topic) + " has no field '" + field +
                                        "'; fields of its first message: " + field_list(j) +
                                        "; " + pick(command, topic));
        s.field = field;
      }
      const json* v = find_field(j, field);
      if (!v)
        throw InputError(path, 0, where() + " has no field '" + field + "' (message 1 has it)");
      // The codec writes non-finite doubles as the strings "NaN", "Infinity", "-Infinity".
      if (!v->is_number() || !(std::abs(v->get<double>()) <= kMaxFitMagnitude)) {
        std::string shown = v->dump();
        if (shown.size() > 40) shown = shown.substr(0, 40) + "...";
        throw InputError(path, 0, where() + ": field '" + field + "' is " + shown +
                                      ", not a finite number up to 1e50 in magnitude");
      }
      s.stamp.push_back(static_cast<int64_t>(refs[i].log_time));
      s.value.push_back(v->get<double>());
    }
    return s;
  }
};

// The plant executes the latest command it received. Samples at the response's stamps hold
// that command; a change of command between two responses adds a sample at its own stamp with
// no response (y NaN), so the model sees when it changed, not only the next response after
// it (which would shorten the delay by half a response period). Responses before the first
// command are dropped.
ResponseLog align(const std::string& path, Channel ch, const Stream& cmd, const Stream& resp) {
  ResponseLog log;
  log.channel = ch;
  log.file = path;
  log.source = cmd.name() + " -> " + resp.name();
  for (size_t i = 1; i < resp.stamp.size(); ++i)
    if (resp.stamp[i] == resp.stamp[i - 1])
      throw InputError(path, 0, "response topic '" + resp.topic + "' messages " +
                                    std::to_string(i) + " and " + std::to_string(i + 1) +
                                    " have the same stamp (" + std::to_string(resp.stamp[i]) +
                                    " ns): a response needs one value per time");
  std::vector<double> command_t;  // s from the first command, from integer ns
  for (int64_t s : cmd.stamp) command_t.push_back(static_cast<double>(s - cmd.stamp[0]) * 1e-9);
  log.period_s = median_step(command_t);
  const size_t first = static_cast<size_t>(
      std::lower_bound(resp.stamp.begin(), resp.stamp.end(), cmd.stamp.front()) -
      resp.stamp.begin());
  size_t measured = 0;
  if (first < resp.stamp.size()) {
    const int64_t t0 = resp.stamp[first];
    // Differences of integer nanoseconds: epoch stamps in double seconds keep only ~0.2 us.
    auto push = [&](int64_t stamp, double u, double y) {
      log.t.push_back(static_cast<double>(stamp - t0) * 1e-9);
      log.u.push_back(u);
      log.y.push_back(y);
    };
    size_t next = 0;  // first command not yet in effect
    while (next < cmd.stamp.size() && cmd.stamp[next] <= t0) ++next;
    double held = cmd.value[next - 1];
    for (size_t i = first; i < resp.stamp.size(); ++i) {
      for (; next < cmd.stamp.size() && cmd.stamp[next] <= resp.stamp[i]; ++next) {
        const double u = cmd.value[next];
        if (u != held && cmd.stamp[next] < resp.stamp[i]) {
          // Several changes at one stamp: the last one counts.
          if (std::isnan(log.y.back()) && log.t.back() == (cmd.stamp[next] - t0) * 1e-9)
            log.u.back() = u;
          else
            push(cmd.stamp[next], u, NAN);
        }
        held = u;
      }
      push(resp.stamp[i], held, resp.value[i]);
      ++measured;
    }
  }
  if (log.period_s <= 0) log.period_s = median_step(log.t);  // a single command
  if (measured < kMinResponseSamples)
    throw InputError(path, 0, "channel '" + std::string(channel_name(ch)) + "' (" + log.source +
                                  ") has only " + std::to_string(measured) +
                                  " samples (responses at or after the first command, of " +
                                  std::to_string(resp.stamp.size()) +
                                  " responses); identifying a plant needs at least " +
                                  std::to_string(kMinResponseSamples) +
                                  " (a few seconds of commands that change)");
  return log;
}

bool command_changes(const ResponseLog& log) {
  const auto [lo, hi] = std::minmax_element(log.u.begin(), log.u.end());
  return *lo != *hi;
}

std::string constant_command(const ResponseLog& log) {
  return "channel '" + std::string(channel_name(log.channel)) + "' (" + log.source +
         "): the command never changes, so the response says nothing about the plant; log a "
         "run with steps or turns";
}

Channel parse_channel(const std::string& path, const std::string& name) {
  try {
    return channel_from_name(name);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, 0, e.what());
  }
}

// TOPIC[:FIELD]: a topic of the log taken whole first, so topics holding ':' still work.
std::pair<std::string, std::string> split_selection(const rec::McapReader& r,
                                                    const std::string& spec) {
  const size_t colon = spec.rfind(':');
  if (r.find_topic(spec) || colon == std::string::npos) return {spec, ""};
  return {spec.substr(0, colon), spec.substr(colon + 1)};
}

std::vector<ResponseLog> read_explicit(const Reading& in, const ResponseLogOptions& o) {
  const Channel ch = parse_channel(in.path, o.channel);
  const auto [ct, cf] = split_selection(in.reader, o.command);
  const auto [rt, rf] = split_selection(in.reader, o.response);
  for (const auto& [spec, field] : {std::pair{o.command, cf}, std::pair{o.response, rf}})
    if (field.empty() && !spec.empty() && spec.back() == ':')
      throw InputError(in.path, 0, "'" + spec + "': empty FIELD after ':'; give TOPIC alone "
                                                "or TOPIC:FIELD (a dotted path, e.g. "
                                                "angular_velocity.z)");
  ResponseLog log = align(in.path, ch, in.read(true, ct, cf, ch), in.read(false, rt, rf, ch));
  if (!command_changes(log)) throw InputError(in.path, 0, constant_command(log));
  return {std::move(log)};
}

// The base's channels from the log's only VelocityCommand and OdometryPose channels.
std::vector<ResponseLog> read_detected(const Reading& in, const ResponseLogOptions& o,
                                       std::vector<std::string>* notes) {
  std::vector<Channel> wanted{Channel::Rotation, Channel::Speed};
  if (!o.channel.empty()) {
    const Channel ch = parse_channel(in.path, o.channel);
    if (ch == Channel::Pan || ch == Channel::Tilt)
      throw InputError(in.path, 0,
                       std::string(channel_name(ch)) + ": the head's measured angle has no "
                       "message type of its own, so name its streams: --command TOPIC[:FIELD] "
                       "--response TOPIC[:FIELD] (e.g. --command head.command:pan_rate); topics: " +
                           topic_list(in.reader));
    wanted = {ch};
  }
  std::vector<std::string> commands, odometry;
  for (const auto& [id, c] : in.reader.channels()) {
    const std::string type = type_of(in.reader, c);
    if (type == "VelocityCommand") commands.push_back(c.topic);
    if (type == "OdometryPose") odometry.push_back(c.topic);
  }
  auto check_one = [&](const std::vector<std::string>& found, const std::string& type,
                       const std::string& what) {
    if (found.size() == 1) return;
    std::string list;
    for (const std::string& t : found) list += (list.empty() ? "" : ", ") + t;
    throw InputError(
        in.path, 0,
        found.empty()
            ? "no " + type + " channel (" + what + "); its topics: " + topic_list(in.reader) +
                  "; record it, or name the streams with " + kSelectHint
            : "several " + type + " channels (" + list + "); pick one with " + kSelectHint +
                  " (FIELD may be left out for tether types)" + in.truncation());
  };
  check_one(commands, "VelocityCommand", "the base's commands");
  check_one(odometry, "OdometryPose", "the base's measured motion");

  std::vector<ResponseLog> out;
  std::vector<std::string> constant, skipped;
  for (Channel ch : wanted) {
    ResponseLog log = align(in.path, ch, in.read(true, commands[0], "", ch),
                            in.read(false, odometry[0], "", ch));
    if (command_changes(log)) {
      out.push_back(std::move(log));
      continue;
    }
    if (!o.channel.empty()) throw InputError(in.path, 0, constant_command(log));
    // A run that only turns has constant speed commands (and the other way round): not a
    // mistake, just nothing to learn about that axis.
    constant.push_back(channel_name(ch) + std::string(" (") + log.source + ")");
    skipped.push_back(in.path + ": " + channel_name(ch) + " skipped: its command (" +
                      log.source + ") is " + json(log.u[0]).dump() + " throughout");
  }
  if (out.empty())
    throw InputError(in.path, 0,
                     "nothing to identify: the commands of " + constant[0] + " and " +
                         constant[1] + " never change; log a run with turns and speed steps");
  if (notes) notes->insert(notes->end(), skipped.begin(), skipped.end());
  return out;
}

}  // namespace

void check_response_options(const ResponseLogOptions& o) {
  if (o.command.empty() != o.response.empty())
    throw std::invalid_argument(
        std::string(o.command.empty() ? "--response" : "--command") +
        " without " + (o.command.empty() ? "--command" : "--response") +
        ": name both streams of the channel (" + kSelectHint + ")");
  if (!o.command.empty() && o.channel.empty())
    throw std::invalid_argument("--command and --response need --channel (pan, tilt, rotation "
                                "or speed): it picks the plant model and the controller to tune");
}

std::vector<ResponseLog> read_response_mcap(const std::string& path,
                                            const ResponseLogOptions& options,
                                            std::vector<std::string>* notes) {
  check_response_options(options);
  try {
    const rec::McapReader reader(path);
    const Reading in{path, reader, !options.command.empty()};
    // A log cut short by a crash still holds every message before the cut; a damaged one
    // only those a CRC vouches for (none: refused).
    const std::string note = log_integrity_note(path, reader);
    if (notes && !note.empty()) notes->push_back(note);
    return in.explicit_selection ? read_explicit(in, options) : read_detected(in, options, notes);
  } catch (const rec::McapError& e) {
    throw InputError(path, 0, e.what());
  }
}

}  // namespace tether::fit
