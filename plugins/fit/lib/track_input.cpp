// Picks the reader for each input file by its content, so users can mix formats freely.
#include <fstream>

#include "log_integrity.hpp"
#include "mcap_reader.hpp"
#include "track_readers.hpp"

namespace tether::fit {

TrackFormat sniff_track_format(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  if (record::is_mcap_file(path)) return TrackFormat::Mcap;
  refuse_partial_magic(path);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (first && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);  // UTF-8 BOM
    first = false;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    return line.find(',') != std::string::npos ? TrackFormat::Csv : TrackFormat::Eth;
  }
  throw InputError(path, 0,
                   "empty file: expected CSV 'track,t,x,y', ETH/UCY 'frame id x y' rows or an "
                   "MCAP log");
}

TrackSet read_tracks(const std::vector<std::string>& paths, const InputOptions& options,
                     std::vector<std::string>* notes) {
  TrackSet all;
  for (const std::string& p : paths) {
    switch (sniff_track_format(p)) {
      case TrackFormat::Csv: all.append(read_track_csv(p)); break;
      case TrackFormat::Eth: all.append(read_eth(p, options.eth)); break;
      case TrackFormat::Mcap: all.append(read_track_log(p, options.log, notes)); break;
    }
  }
  return all;
}

}  // namespace tether::fit
