#include "response_log.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <numeric>
#include <stdexcept>

#include "csv_table.hpp"
#include "log_integrity.hpp"
#include "mcap_reader.hpp"
#include "track_data.hpp"

namespace tether::fit {

const char* channel_name(Channel c) {
  switch (c) {
    case Channel::Pan: return "pan";
    case Channel::Tilt: return "tilt";
    case Channel::Rotation: return "rotation";
    case Channel::Speed: return "speed";
  }
  return "?";
}

Channel channel_from_name(const std::string& name) {
  for (Channel c : {Channel::Pan, Channel::Tilt, Channel::Rotation, Channel::Speed})
    if (name == channel_name(c)) return c;
  throw std::invalid_argument("unknown channel '" + name + "': use pan, tilt, rotation or speed");
}

namespace {

void read_response_csv(const std::string& path, const std::string& default_channel,
                       std::vector<ResponseLog>* out) {
  const CsvTable table = CsvTable::read(path);
  table.require({"t", "command", "response"});
  const int cc = table.column("channel"), ct = table.column("t"), cu = table.column("command"),
            cy = table.column("response");
  if (cc < 0 && default_channel.empty())
    throw InputError(path, 1, "no 'channel' column: add one (pan, tilt, rotation, speed) or "
                              "give --channel");
  struct Row { double t, u, y; int line; };
  std::map<Channel, std::vector<Row>> rows;
  for (size_t r = 0; r < table.rows(); ++r) {
    Channel ch;
    try {
      ch = channel_from_name(cc >= 0 ? table.cell(r, cc) : default_channel);
    } catch (const std::invalid_argument& e) {
      throw InputError(path, cc >= 0 ? table.line(r) : 0, e.what());
    }
    rows[ch].push_back({table.number(r, ct), table.number(r, cu), table.number(r, cy),
                        table.line(r)});
  }
  if (rows.empty()) throw InputError(path, 0, "no data rows after the header");
  for (auto& [ch, v] : rows) {
    std::stable_sort(v.begin(), v.end(), [](const Row& a, const Row& b) { return a.t < b.t; });
    for (size_t i = 1; i < v.size(); ++i)
      if (v[i].t == v[i - 1].t)
        throw InputError(path, v[i].line, "two rows of channel '" + std::string(channel_name(ch)) +
                                              "' at t = " + std::to_string(v[i].t) +
                                              " (the other is line " +
                                              std::to_string(v[i - 1].line) + ")");
    if (v.size() < kMinResponseSamples)
      throw InputError(path, v.back().line,
                       "channel '" + std::string(channel_name(ch)) + "' has only " +
                           std::to_string(v.size()) +
                           " rows; identifying a plant needs at least " +
                           std::to_string(kMinResponseSamples) + " (a few seconds of "
                           "commands that change)");
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end(),
                                              [](const Row& a, const Row& b) { return a.u < b.u; });
    if (lo->u == hi->u)
      throw InputError(path, v.front().line,
                       "channel '" + std::string(channel_name(ch)) +
                           "': the command never changes, so the response says nothing about "
                           "the plant; log a run with steps or turns");
    ResponseLog log;
    log.channel = ch;
    log.file = path;
    for (const Row& r : v) log.t.push_back(r.t), log.u.push_back(r.u), log.y.push_back(r.y);
    log.period_s = median_step(log.t);  // a row per controller period
    out->push_back(std::move(log));
  }
}

}  // namespace

double median_step(const std::vector<double>& t) {
  if (t.size() < 2) return 0;
  std::vector<double> dt;
  dt.reserve(t.size() - 1);
  for (size_t i = 1; i < t.size(); ++i) dt.push_back(t[i] - t[i - 1]);
  std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
  return dt[dt.size() / 2];
}

std::vector<ResponseLog> read_response_logs(const std::vector<std::string>& paths,
                                            const ResponseLogOptions& options,
                                            std::vector<std::string>* notes) {
  check_response_options(options);
  std::vector<ResponseLog> out;
  for (const std::string& path : paths) {
    if (record::is_mcap_file(path)) {
      for (ResponseLog& log : read_response_mcap(path, options, notes))
        out.push_back(std::move(log));
    } else {
      refuse_partial_magic(path);
      read_response_csv(path, options.channel, &out);
    }
  }
  return out;
}

void write_response_log(const ResponseLog& log, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot write");
  f.precision(17);
  f << "channel,t,command,response\n";
  for (size_t i = 0; i < log.t.size(); ++i)
    f << channel_name(log.channel) << "," << log.t[i] << "," << log.u[i] << "," << log.y[i] << "\n";
  if (!f) throw std::runtime_error(path + ": write failed");
}

}  // namespace tether::fit
