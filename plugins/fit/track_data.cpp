#include "track_data.hpp"

#include <algorithm>
#include <cmath>

namespace tether::fit {
namespace {

std::string prefix(const std::string& file, int line) {
  return line > 0 ? file + ":" + std::to_string(line) + ": " : file + ": ";
}

// Drops leading and trailing misses: they carry no information for the filter.
std::vector<Detection> trimmed(std::vector<Detection> steps) {
  auto first = std::find_if(steps.begin(), steps.end(), [](const Detection& d) { return d.present; });
  if (first == steps.end()) return {};
  auto last = std::find_if(steps.rbegin(), steps.rend(), [](const Detection& d) { return d.present; });
  return std::vector<Detection>(first, last.base());
}

}  // namespace

InputError::InputError(const std::string& file, int line, const std::string& message)
    : std::runtime_error(prefix(file, line) + message), file_(file), line_(line) {}

int Track::detections() const {
  return static_cast<int>(std::count_if(steps.begin(), steps.end(),
                                        [](const Detection& d) { return d.present; }));
}

int TrackSet::detections() const {
  int n = 0;
  for (const Track& t : tracks) n += t.detections();
  return n;
}

int TrackSet::steps() const {
  int n = 0;
  for (const Track& t : tracks) n += static_cast<int>(t.steps.size());
  return n;
}

void TrackSet::append(TrackSet other) {
  for (Track& t : other.tracks) tracks.push_back(std::move(t));
}

TrackSet normalise_tracks(TrackSet raw, double max_gap_s) {
  TrackSet out;
  for (Track& track : raw.tracks) {
    std::stable_sort(track.steps.begin(), track.steps.end(),
                     [](const Detection& a, const Detection& b) { return a.t < b.t; });
    for (size_t i = 1; i < track.steps.size(); ++i) {
      const Detection &a = track.steps[i - 1], &b = track.steps[i];
      if (a.t == b.t)
        throw InputError(track.file, b.line,
                         "track '" + track.name + "' has two rows at t = " +
                             std::to_string(b.t) + " s (the other is line " +
                             std::to_string(a.line) + "); each time may appear once per track");
    }
    std::vector<Detection> steps = trimmed(std::move(track.steps));
    // Split where detections are further apart than max_gap_s; misses inside the gap go.
    int part = 1;
    std::vector<Detection> current;
    double last_seen = NAN;
    auto flush = [&] {
      current = trimmed(std::move(current));
      if (!current.empty()) {
        Track t;
        t.file = track.file;
        t.name = part == 1 ? track.name : track.name + "#" + std::to_string(part);
        t.steps = std::move(current);
        out.tracks.push_back(std::move(t));
        ++part;
      }
      current.clear();
    };
    for (const Detection& d : steps) {
      if (d.present) {
        if (!std::isnan(last_seen) && d.t - last_seen > max_gap_s) flush();
        last_seen = d.t;
      }
      current.push_back(d);
    }
    flush();
  }
  return out;
}

}  // namespace tether::fit
