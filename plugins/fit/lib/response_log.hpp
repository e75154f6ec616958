// Logs of commands and measured responses, one channel each, for `tether fit gains`:
// CSV `t,command,response` (seconds, the command sent, the response measured), with an
// optional `channel` column so one file can hold several channels; or tether's MCAP logs, where
// a command stream and a response stream are aligned as the plant saw them.
#pragma once

#include <cstddef>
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
  std::string source;  ///< MCAP: "COMMAND_TOPIC:FIELD -> RESPONSE_TOPIC:FIELD"; CSV: empty
  /// time (s, increasing), command (held until the next sample), response. MCAP logs add a
  /// sample where the command changes between two responses, with y NaN (not measured then).
  std::vector<double> t, u, y;
  /// The controller's period, s, which the tuning simulates at: the median step of the
  /// commands (CSV: of the rows).
  double period_s = 0;
};

/// The median of the steps between consecutive values of `t` (0 for fewer than two values).
double median_step(const std::vector<double>& t);

/// Fewest samples a channel needs: a plant is identified from a few seconds of changing commands.
constexpr size_t kMinResponseSamples = 10;

struct ResponseLogOptions {
  /// CSV: the channel of files without a `channel` column. MCAP: the channel of --command and
  /// --response, or, without them, the only base channel taken from the auto-detection.
  std::string channel;
  /// MCAP streams as `TOPIC[:FIELD]` (FIELD: a dotted path into the message's JSON; omitted,
  /// it follows from the channel and the topic's tether type). Both or neither; with channel.
  std::string command, response;
};

/// Reads CSV and MCAP logs, each file by its content (the MCAP magic).
///
/// CSV: a file without a `channel` column takes `options.channel` (empty: error). Rows of one
/// channel are sorted by time; equal times, non-numeric cells, fewer than 10 rows per channel or
/// a constant command throw InputError naming the file and line.
///
/// MCAP: the response's stamps with the latest command at or before each stamp held, plus a
/// sample (y NaN) at each change of command between two responses, so that the identified
/// delay does not depend on the response's rate; responses before the first command are
/// dropped; t in seconds from the first sample, computed in integer nanoseconds; period_s the
/// median step of the commands. Without --command/--response the log's
/// only VelocityCommand and OdometryPose channels give rotation and speed; an auto-detected
/// axis whose command never changes is skipped with a line in `notes`. A truncated log gives
/// its readable part and a line in `notes`. Bad selections or messages throw InputError naming
/// the file, topic, field and message number, listing what the log has.
std::vector<ResponseLog> read_response_logs(const std::vector<std::string>& paths,
                                            const ResponseLogOptions& options,
                                            std::vector<std::string>* notes = nullptr);

/// Throws std::invalid_argument when --command and --response do not come together with
/// --channel.
void check_response_options(const ResponseLogOptions& options);
/// The channels of one MCAP log (see read_response_logs).
std::vector<ResponseLog> read_response_mcap(const std::string& path,
                                            const ResponseLogOptions& options,
                                            std::vector<std::string>* notes = nullptr);

/// Writes one channel as `channel,t,command,response`.
void write_response_log(const ResponseLog& log, const std::string& path);

}  // namespace tether::fit
