// ETH / UCY pedestrian trajectories: `frame id x y [vx vy]`, tab or space separated, in metres,
// annotated every 0.4 s; the frame number counts video frames.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "csv_table.hpp"
#include "track_readers.hpp"

namespace tether::fit {
namespace {

struct EthRow {
  double frame, x, y;
  int line;
};

std::string id_text(double id) {
  std::ostringstream o;
  o << id;
  return o.str();
}

}  // namespace

TrackSet read_eth(const std::string& path, const EthOptions& options) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open file");
  std::map<double, std::vector<EthRow>> by_id;
  std::vector<double> order;
  std::string line;
  int n = 0, rows = 0;
  while (std::getline(in, line)) {
    ++n;
    if (n == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);  // UTF-8 BOM
    std::istringstream fields(line);
    std::vector<std::string> f;
    for (std::string s; fields >> s;) f.push_back(s);
    if (f.empty() || f[0][0] == '#') continue;
    if (f.size() < 4)
      throw InputError(path, n, "expected at least 4 columns 'frame id x y', got " +
                                    std::to_string(f.size()));
    static const char* names[] = {"frame", "id", "x", "y"};
    double v[4];
    for (int i = 0; i < 4; ++i) {
      if (!parse_number(f[i], &v[i]))
        throw InputError(path, n, std::string("column ") + std::to_string(i + 1) + " (" +
                                      names[i] + "): '" + f[i] + "' is not a finite number");
      if (std::abs(v[i]) > kMaxFitMagnitude)
        throw InputError(path, n, std::string("column ") + std::to_string(i + 1) + " (" +
                                      names[i] + "): '" + f[i] +
                                      "' is too large: the fit takes values up to 1e50 in "
                                      "magnitude (its products overflow beyond)");
    }
    auto [it, inserted] = by_id.try_emplace(v[1]);
    if (inserted) order.push_back(v[1]);
    it->second.push_back({v[0], v[2], v[3], n});
    ++rows;
  }
  if (rows == 0) throw InputError(path, 0, "empty file: expected rows 'frame id x y ...'");

  // The annotation step in frames: the most common gap between a pedestrian's frames.
  std::map<long long, int> gaps;
  for (auto& [id, r] : by_id) {
    std::stable_sort(r.begin(), r.end(), [](const EthRow& a, const EthRow& b) { return a.frame < b.frame; });
    for (size_t i = 1; i < r.size(); ++i) {
      const double g = r[i].frame - r[i - 1].frame;
      if (g > 0) ++gaps[std::llround(g * 1000)];
    }
  }
  double fps = options.fps;
  double step = 0;
  if (!gaps.empty()) {
    auto mode = std::max_element(gaps.begin(), gaps.end(),
                                 [](const auto& a, const auto& b) { return a.second < b.second; });
    step = mode->first / 1000.0;
  }
  if (fps <= 0) {
    if (step <= 0)
      throw InputError(path, 0, "cannot tell the frame rate: no pedestrian has two frames; "
                                "give the frame rate (--fps)");
    fps = step / options.annotation_period_s;
  }

  TrackSet set;
  for (double id : order) {
    const std::vector<EthRow>& r = by_id[id];
    Track t;
    t.file = path;
    t.name = path + ":" + id_text(id);
    for (size_t i = 0; i < r.size(); ++i) {
      if (i > 0 && step > 0) {
        // Frames skipped inside a track are missed detections; a longer absence is a gap
        // (filling it would take memory without bound: frame numbers are up to 1e50).
        const double k = (r[i].frame - r[i - 1].frame) / step;
        const long long whole = k <= kMaxEthFilledMisses + 1 ? std::llround(k) : 0;
        if (whole > 1 && std::abs(k - whole) < 1e-6)
          for (long long j = 1; j < whole; ++j) {
            Detection miss;
            miss.present = false;
            miss.t = (r[i - 1].frame + j * step) / fps;
            miss.line = r[i].line;
            t.steps.push_back(miss);
          }
      }
      Detection d;
      d.t = r[i].frame / fps;
      d.z = {r[i].x, r[i].y};
      d.line = r[i].line;
      t.steps.push_back(d);
    }
    set.tracks.push_back(std::move(t));
  }
  return set;
}

}  // namespace tether::fit
