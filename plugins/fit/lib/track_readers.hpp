// Readers of the position data `tether fit kalman` takes: CSV `track,t,x,y`, the ETH/UCY
// trajectory text format, and tether's MCAP logs (a Target stream). Each throws InputError
// naming the file and line of bad data.
#pragma once

#include <string>

#include "track_data.hpp"

namespace tether::fit {

/// CSV with a header holding the columns track, t, x, y (others are ignored): t in seconds,
/// empty x and y for a missed detection. Rows may come in any order.
TrackSet read_track_csv(const std::string& path);

struct EthOptions {
  /// Seconds between consecutive annotated frames (0.4 s in ETH and UCY).
  double annotation_period_s = 0.4;
  /// Video frames per second; 0: derived from the most common frame-number step, which spans
  /// one annotation period (6 in ETH, 10 in UCY).
  double fps = 0;
};

/// Whitespace-separated `frame id x y [...]`, several pedestrians interleaved; grouped by id.
/// Frames a pedestrian skips inside its track become missed detections, up to
/// kMaxEthFilledMisses in a row; a longer absence is left a gap (normalise_tracks splits there).
inline constexpr long long kMaxEthFilledMisses = 1000;
TrackSet read_eth(const std::string& path, const EthOptions& options = {});

struct LogOptions {
  /// Topic of the Target stream; empty: the only Target channel of the log.
  std::string topic;
};

/// The Target messages of one channel of an MCAP log: `present` false is a miss; tracks are
/// told apart by Target.id. A log that is not complete adds a line to `notes` saying what was
/// read and what was not: a cut end gives its readable part; a damaged log only its messages
/// a CRC vouches for, and an InputError when none (see log_integrity.hpp).
TrackSet read_track_log(const std::string& path, const LogOptions& options = {},
                        std::vector<std::string>* notes = nullptr);

struct InputOptions {
  EthOptions eth;
  LogOptions log;
};

enum class TrackFormat { Csv, Eth, Mcap };
/// Decides by content: MCAP magic, a comma-separated header, else ETH text. A file that ends
/// inside the MCAP magic is an InputError (a truncated log, not text).
TrackFormat sniff_track_format(const std::string& path);

/// Reads any mix of files, each by its sniffed format; `notes` as read_track_log's.
TrackSet read_tracks(const std::vector<std::string>& paths, const InputOptions& options = {},
                     std::vector<std::string>* notes = nullptr);

}  // namespace tether::fit
