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
  // Rows per track first, so each track's steps are allocated once: regrowing vectors (and
  // the fresh pages they touch) cost more than parsing the numbers.
  std::map<std::string, Track> by_id;
  std::vector<std::string> order;
  {
    std::map<std::string, size_t> counts;
    for (size_t r = 0; r < table.rows(); ++r) ++counts[table.cell(r, ct)];
    for (const auto& [id, n] : counts) by_id[id].steps.reserve(n);
  }
  Track* current = nullptr;  // rows of one track usually come together
  std::string current_id;
  for (size_t r = 0; r < table.rows(); ++r) {
    const std::string id = table.cell(r, ct);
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
    if (!current || id != current_id) {
      current = &by_id[id];
      current_id = id;
      if (current->name.empty()) {
        current->name = path + ":" + id;
        current->file = path;
        order.push_back(id);
      }
    }
    current->steps.push_back(d);
  }
  TrackSet set;
  for (const std::string& id : order) set.tracks.push_back(std::move(by_id[id]));
  return set;
}

}  // namespace tether::fit
