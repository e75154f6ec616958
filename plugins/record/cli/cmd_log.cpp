// `tether log info PATH`: what a log holds (channels, schemas, types, counts, time range) and
// whether it is whole. PATH is an MCAP file (tether's JSON logs, rosbag2 .mcap files) or a
// rosbag2 bag folder (metadata.yaml and its .mcap files: the bag's topics and counts as the
// metadata gives them, then each file). A truncated or corrupt log prints its readable part,
// then the error (exit 2).
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "tether/cli.hpp"
#include "mcap_reader.hpp"
#include "packet_codec.hpp"
#include "rosbag2.hpp"

namespace {

using namespace tether::record;

struct ChannelStats {
  uint64_t count = 0, bytes = 0, first = 0, last = 0;
  uint64_t decoded = 0, decode_errors = 0;
  std::string first_error;
};

std::string seconds(uint64_t ns) {
  return fmt::format("{}.{:09d}", ns / 1'000'000'000, ns % 1'000'000'000);
}

// The tether type(s) a channel reads as: its JSON type, or for cdr each ROS 2 form's type.
std::string type_of(const McapChannel& c, const McapSchema* schema) {
  if (c.message_encoding != "cdr") return channel_tether_type(c, schema);
  std::string out;
  for (const auto& [type, codec] : rosbag2::ros2_readers(c, schema))
    if (out.find(type) == std::string::npos) out += (out.empty() ? "" : "|") + type;
  return out;
}

// One file; `out_json`, when given, gets its JSON object (as_json: instead of printing it;
// else only the file and its message count, beside the table).
int file_info(const std::string& path, bool check, bool as_json, nlohmann::json* out_json) {
  std::unique_ptr<McapReader> reader;
  try {
    reader = std::make_unique<McapReader>(path);
  } catch (const McapError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  std::map<uint16_t, ChannelStats> stats;
  uint64_t start = 0, end = 0;
  const auto& messages = reader->messages();
  for (const McapMessageRef& m : messages) {
    ChannelStats& s = stats[m.channel_id];
    if (s.count == 0 || m.log_time < s.first) s.first = m.log_time;
    if (s.count == 0 || m.log_time > s.last) s.last = m.log_time;
    ++s.count;
    s.bytes += m.data_size;
    if (&m == &messages.front() || m.log_time < start) start = m.log_time;
    if (&m == &messages.front() || m.log_time > end) end = m.log_time;
  }
  if (check) {
    for (const McapMessageRef& m : messages) {
      const McapChannel& c = reader->channels().at(m.channel_id);
      if (c.message_encoding == "cdr") {
        // A ROS 2 message: decoded when any ROS 2 form of its schema reads it.
        const auto forms = rosbag2::ros2_readers(c, reader->schema_of(c));
        if (forms.empty()) continue;
        ChannelStats& s = stats[m.channel_id];
        std::string why;
        const std::string data = reader->read_data(m);
        for (const auto& [type, codec] : forms) {
          try {
            tether::Ros2Header h;
            codec->decode(data, &h);
            why.clear();
            break;
          } catch (const std::exception& e) {
            if (why.empty()) why = e.what();
          }
        }
        if (why.empty()) {
          ++s.decoded;
        } else if (s.decode_errors++ == 0) {
          s.first_error = fmt::format("message at byte {}: {}", m.data_offset, why);
        }
        continue;
      }
      const std::string type = channel_tether_type(c, reader->schema_of(c));
      // Known: JSON of a type registered with a decoder (the framework's, or a loaded plugin's).
      if (type.empty() || c.message_encoding != "json" || !is_decodable(type)) continue;
      try {
        decode_packet(type, reader->read_data(m), static_cast<int64_t>(m.log_time));
        ++stats[m.channel_id].decoded;
      } catch (const std::exception& e) {
        ChannelStats& s = stats[m.channel_id];
        if (s.decode_errors++ == 0)
          s.first_error = fmt::format("message at byte {}: {}", m.data_offset, e.what());
      }
    }
  }
  const McapStatus& st = reader->status();
  uint64_t decode_errors = 0;

  nlohmann::json channels = nlohmann::json::array();
  for (const auto& [id, c] : reader->channels()) {
    const McapSchema* schema = reader->schema_of(c);
    const ChannelStats& s = stats[id];
    decode_errors += s.decode_errors;
    nlohmann::json j = {{"id", id},
                        {"topic", c.topic},
                        {"schema", schema ? schema->name : ""},
                        {"schema_encoding", schema ? schema->encoding : ""},
                        {"message_encoding", c.message_encoding},
                        {"tether_type", type_of(c, schema)},
                        {"messages", s.count},
                        {"bytes", s.bytes}};
    if (s.count) {
      j["start_ns"] = s.first;
      j["end_ns"] = s.last;
    }
    if (check) {
      j["decoded"] = s.decoded;  // messages read back as their type (0: a type not known here)
      j["decode_errors"] = s.decode_errors;
    }
    channels.push_back(std::move(j));
  }

  if (as_json) {
    nlohmann::json out = {{"file", path},
                          {"library", reader->library()},
                          {"profile", reader->profile()},
                          {"complete", st.complete},
                          {"messages", messages.size()},
                          {"channels", channels},
                          {"file_bytes", st.file_size},
                          {"readable_bytes", st.readable_bytes}};
    if (!messages.empty()) {
      out["start_ns"] = start;
      out["end_ns"] = end;
      out["duration_s"] = static_cast<double>(end - start) * 1e-9;
    }
    if (!st.complete) out["error"] = st.describe(messages.size());
    out["chunks"] = reader->chunk_compressions();
    for (const McapMetadata& m : reader->metadata())
      if (m.name == "rosbag2" && m.entries.count("ROS_DISTRO"))
        out["ros_distro"] = m.entries.at("ROS_DISTRO");
    if (out_json) *out_json = std::move(out);
    else std::cout << out.dump() << "\n";
  } else {
    std::cout << fmt::format("file:      {} ({} bytes)\n", path, st.file_size);
    std::cout << fmt::format("library:   {}{}\n", reader->library(),
                             reader->profile().empty() ? "" : " profile " + reader->profile());
    std::cout << fmt::format("messages:  {}\n", messages.size());
    if (!messages.empty())
      std::cout << fmt::format("time:      {} .. {} s ({:.3f} s)\n", seconds(start), seconds(end),
                               static_cast<double>(end - start) * 1e-9);
    std::string chunks;
    for (const auto& [compression, n] : reader->chunk_compressions())
      chunks += fmt::format("{}{} {}", chunks.empty() ? "" : ", ", n, compression);
    std::cout << fmt::format("chunks:    {}\n", chunks.empty() ? "none (unchunked)" : chunks);
    for (const McapMetadata& m : reader->metadata())
      if (m.name == "rosbag2" && m.entries.count("ROS_DISTRO"))
        std::cout << fmt::format("rosbag2:   ros_distro {}\n", m.entries.at("ROS_DISTRO"));
    std::cout << fmt::format("integrity: {}{}{}\n", st.complete ? "complete" : "TRUNCATED",
                             st.data_crc_checked ? ", data CRC ok" : "",
                             st.summary_crc_checked ? ", summary CRC ok" : "");
    std::cout << fmt::format("channels:  {}\n", reader->channels().size());
    std::cout << fmt::format("  {:>3}  {:<24} {:<30} {:<6} {:<16} {:>8} {:>8}\n", "id", "topic",
                             "schema", "enc", "type", "count", "hz");
    for (const nlohmann::json& c : channels) {
      const uint64_t n = c["messages"];
      double hz = 0;
      if (n > 1) {
        const uint64_t a = c["start_ns"], b = c["end_ns"];
        if (b > a) hz = static_cast<double>(n - 1) / (static_cast<double>(b - a) * 1e-9);
      }
      std::cout << fmt::format("  {:>3}  {:<24} {:<30} {:<6} {:<16} {:>8} {:>8.2f}\n",
                               c["id"].get<int>(), c["topic"].get<std::string>(),
                               c["schema"].get<std::string>(),
                               c["message_encoding"].get<std::string>(),
                               c["tether_type"].get<std::string>(), n, hz);
    }
    for (const auto& [id, s] : stats)
      if (s.decode_errors)
        std::cout << fmt::format("  channel {}: {} messages do not decode; first: {}\n", id,
                                 s.decode_errors, s.first_error);    if (out_json) *out_json = {{"file", path}, {"messages", messages.size()}};
  }
  if (!st.complete) {
    std::cerr << "error: '" << path << "': " << st.describe(messages.size()) << "\n";
    return 2;
  }
  if (decode_errors) {
    std::cerr << "error: '" << path << "': " << decode_errors << " messages do not decode\n";
    return 2;
  }
  return 0;
}

// A bag folder: its metadata (or, without metadata.yaml, what its files hold), then each file.
int bag_info(const std::string& dir, bool check, bool as_json) {
  rosbag2::BagInfo info;
  bool has_meta = false;
  std::vector<std::string> files;
  try {
    files = rosbag2::bag_files(dir, &info, &has_meta);
  } catch (const McapError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  int rc = 0;
  nlohmann::json per_file = nlohmann::json::array();
  for (const std::string& f : files) {
    nlohmann::json j;
    if (!as_json && f != files.front()) std::cout << "\n";
    const int r = std::filesystem::exists(f) ? file_info(f, check, as_json, &j)
                                            : (std::cerr << "error: bag '" << dir << "' lists '" << f
                                                         << "', which is not there\n", 2);
    rc = std::max(rc, r);
    per_file.push_back(j.is_null() ? nlohmann::json{{"file", f}, {"error", "missing"}} : j);
  }
  // What the bag says it holds, against what its files hold.
  uint64_t in_files = 0;
  for (const nlohmann::json& j : per_file)
    if (j.contains("messages")) in_files += j["messages"].get<uint64_t>();
  if (as_json) {
    nlohmann::json out = {{"bag", dir}, {"metadata_yaml", has_meta}, {"files", per_file}};
    if (has_meta) {
      nlohmann::json topics = nlohmann::json::array();
      for (const rosbag2::TopicInfo& t : info.topics)
        topics.push_back({{"topic", t.name}, {"type", t.type}, {"messages", t.message_count},
                          {"serialization_format", t.serialization_format}});
      out["ros_distro"] = info.ros_distro;
      out["storage_identifier"] = info.storage_identifier;
      out["messages"] = info.message_count;
      out["start_ns"] = info.starting_time_ns;
      out["duration_s"] = static_cast<double>(info.duration_ns) * 1e-9;
      out["topics"] = topics;
    }
    std::cout << out.dump() << "\n";
  } else if (has_meta) {
    std::cout << fmt::format("\nbag:       {} (metadata.yaml version {}, ros_distro {}, {} file{})\n",
                             dir, info.version, info.ros_distro, files.size(),
                             files.size() == 1 ? "" : "s");
    std::cout << fmt::format("messages:  {}\n", info.message_count);
    std::cout << fmt::format("time:      {} s for {:.3f} s\n", seconds(info.starting_time_ns),
                             static_cast<double>(info.duration_ns) * 1e-9);
    std::cout << fmt::format("  {:<24} {:<36} {:>8}\n", "topic", "type", "count");
    for (const rosbag2::TopicInfo& t : info.topics)
      std::cout << fmt::format("  {:<24} {:<36} {:>8}\n", t.name, t.type, t.message_count);
  } else {
    std::cout << fmt::format("\nbag:       {} (no metadata.yaml: `ros2 bag reindex` makes one; the "
                             "files above are what it holds)\n", dir);
  }
  if (has_meta && rc == 0 && in_files != info.message_count) {
    std::cerr << "error: bag '" << dir << "': metadata.yaml says " << info.message_count
              << " messages, its files hold " << in_files << "\n";
    rc = 2;
  }
  return rc;
}

int log_info(const std::string& path, bool check, bool as_json) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return bag_info(path, check, as_json);
  return file_info(path, check, as_json, nullptr);
}

}  // namespace

TETHER_CLI_COMMAND([](CLI::App& app) {
  auto* log = app.add_subcommand("log", "Inspect MCAP logs and rosbag2 bags");
  log->require_subcommand(1);
  auto* info = log->add_subcommand("info", "Channels, schemas, message counts and time range");
  auto path = std::make_shared<std::string>();
  auto check = std::make_shared<bool>(false);
  auto json = std::make_shared<bool>(false);
  info->add_option("PATH", *path, "MCAP log, or rosbag2 bag folder")->required();
  info->add_flag("--check", *check,
                 "also decode every message of a known type: JSON of the framework's types or "
                 "one a loaded plugin registers, cdr of a mapped ROS 2 type");
  info->add_flag("--json", *json, "print one JSON object instead of the table");
  info->callback([=] {
    const int rc = log_info(*path, *check, *json);
    if (rc != 0) tether::cli::fail(rc);
  });
});
