// Logs of commands and measured responses, one channel each, for `tether fit gains`:
// CSV `t,command,response` (seconds, the command sent, the response measured), with an
// optional `channel` column so one file can hold several channels.
#pragma once

#include <string>
#include <vector>

namespace tether::fit {

/// pan, tilt: command = head rate (rad/s), response = head angle (rad).
/// rotation: command = base turn rate (rad/s), response = measured turn rate (rad/s).
/// speed: command = forward speed (m/s), response = measured speed (m/s).
enum class Channel { Pan, Tilt, Rotation, Speed };
const char* channel_name(Channel c);
/// Throws std::invalid_argument listing the names for an unknown one.
Channel channel_from_name(const std::string& name);

struct ResponseLog {
  Channel channel = Channel::Pan;
  std::string file;
  std::vector<double> t, u, y;  ///< time (s, increasing), command, response
};

/// Reads CSV logs; a file without a `channel` column takes `default_channel` (empty: error).
/// Rows of one channel are sorted by time; equal times, non-numeric cells, fewer than 10 rows
/// per channel or a constant command throw InputError naming the file and line.
std::vector<ResponseLog> read_response_logs(const std::vector<std::string>& paths,
                                            const std::string& default_channel);

/// Writes one channel as `channel,t,command,response`.
void write_response_log(const ResponseLog& log, const std::string& path);

}  // namespace tether::fit
