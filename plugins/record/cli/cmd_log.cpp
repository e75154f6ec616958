// `tether log info FILE`: what a log holds (channels, schemas, counts, time range) and whether
// it is whole. A truncated or corrupt log prints its readable part, then the error (exit 2).
#include <fmt/format.h>

#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "tether/cli.hpp"
#include "mcap_reader.hpp"
#include "packet_codec.hpp"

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

int log_info(const std::string& path, bool check, bool as_json) {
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
                        {"tether_type", channel_tether_type(c, schema)},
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
    std::cout << out.dump() << "\n";
  } else {
    std::cout << fmt::format("file:      {} ({} bytes)\n", path, st.file_size);
    std::cout << fmt::format("library:   {}{}\n", reader->library(),
                             reader->profile().empty() ? "" : " profile " + reader->profile());
    std::cout << fmt::format("messages:  {}\n", messages.size());
    if (!messages.empty())
      std::cout << fmt::format("time:      {} .. {} s ({:.3f} s)\n", seconds(start), seconds(end),
                               static_cast<double>(end - start) * 1e-9);
    std::cout << fmt::format("integrity: {}{}{}\n", st.complete ? "complete" : "TRUNCATED",
                             st.data_crc_checked ? ", data CRC ok" : "",
                             st.summary_crc_checked ? ", summary CRC ok" : "");
    std::cout << fmt::format("channels:  {}\n", reader->channels().size());
    std::cout << fmt::format("  {:>3}  {:<24} {:<26} {:<6} {:<16} {:>8} {:>8}\n", "id", "topic",
                             "schema", "enc", "type", "count", "hz");
    for (const nlohmann::json& c : channels) {
      const uint64_t n = c["messages"];
      double hz = 0;
      if (n > 1) {
        const uint64_t a = c["start_ns"], b = c["end_ns"];
        if (b > a) hz = static_cast<double>(n - 1) / (static_cast<double>(b - a) * 1e-9);
      }
      std::cout << fmt::format("  {:>3}  {:<24} {:<26} {:<6} {:<16} {:>8} {:>8.2f}\n",
                               c["id"].get<int>(), c["topic"].get<std::string>(),
                               c["schema"].get<std::string>(),
                               c["message_encoding"].get<std::string>(),
                               c["tether_type"].get<std::string>(), n, hz);
    }
    for (const auto& [id, s] : stats)
      if (s.decode_errors)
        std::cout << fmt::format("  channel {}: {} messages do not decode; first: {}\n", id,
                                 s.decode_errors, s.first_error);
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

}  // namespace

TETHER_CLI_COMMAND([](CLI::App& app) {
  auto* log = app.add_subcommand("log", "Inspect MCAP logs written by mcap_recorder");
  log->require_subcommand(1);
  auto* info = log->add_subcommand("info", "Channels, schemas, message counts and time range");
  auto path = std::make_shared<std::string>();
  auto check = std::make_shared<bool>(false);
  auto json = std::make_shared<bool>(false);
  info->add_option("FILE", *path, "MCAP log")->required();
  info->add_flag("--check", *check,
                 "also decode every JSON message of a known type (the framework's, or one a "
                 "loaded plugin registers)");
  info->add_flag("--json", *json, "print one JSON object instead of the table");
  info->callback([=] {
    const int rc = log_info(*path, *check, *json);
    if (rc != 0) tether::cli::fail(rc);
  });
});
