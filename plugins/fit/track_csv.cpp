// CSV track files: `track,t,x,y`, one row per time step, empty x and y for a miss.
#include <map>

#include "csv_table.hpp"
#include "track_readers.hpp"

namespace tether::fit {

TrackSet read_track_csv(const std::string& path) {
  const CsvTable table = CsvTable::read(path);
  table.require({"track", "t", "x", "y"});
  if (table.rows() == 0) throw InputError(path, 0, "no data rows after the header");
  const int ct = table.column("track"), cx = table.column("x"), cy = table.column("y"),
            ctime = table.column("t");
  std::map<std::string, Track> by_id;
  std::vector<std::string> order;
  for (size_t r = 0; r < table.rows(); ++r) {
    const std::string& id = table.cell(r, ct);
    if (id.empty()) throw InputError(path, table.line(r), "column 'track' is empty; name the track");
    Detection d;
    d.line = table.line(r);
    d.t = table.number(r, ctime);
    const bool ex = table.empty(r, cx), ey = table.empty(r, cy);
    if (ex != ey)
      throw InputError(path, d.line,
                       "only one of x and y is empty; leave both empty for a missed detection");
    d.present = !ex;
    if (d.present) d.z = {table.number(r, cx), table.number(r, cy)};
    auto [it, inserted] = by_id.try_emplace(id);
    if (inserted) {
      it->second.name = path + ":" + id;
      it->second.file = path;
      order.push_back(id);
    }
    it->second.steps.push_back(d);
  }
  TrackSet set;
  for (const std::string& id : order) set.tracks.push_back(std::move(by_id[id]));
  return set;
}

}  // namespace tether::fit
