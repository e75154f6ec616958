#include "track_data.hpp"

#include <algorithm>
#include <cmath>

namespace tether::fit {
namespace {

std::string prefix(const std::string& file, int line) {
  return line > 0 ? file + ":" + std::to_string(line) + ": " : file + ": ";
}

// Drops leading and trailing misses of steps[begin, end): they carry no information for the
// filter. Narrows the range in place; the steps are not copied.
void trim(const std::vector<Detection>& steps, size_t* begin, size_t* end) {
  while (*begin < *end && !steps[*begin].present) ++*begin;
  while (*end > *begin && !steps[*end - 1].present) --*end;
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
  auto by_time = [](const Detection& a, const Detection& b) { return a.t < b.t; };
  for (Track& track : raw.tracks) {
    std::vector<Detection>& steps = track.steps;
    if (!std::is_sorted(steps.begin(), steps.end(), by_time))
      std::stable_sort(steps.begin(), steps.end(), by_time);
    for (size_t i = 1; i < steps.size(); ++i) {
      const Detection &a = steps[i - 1], &b = steps[i];
      if (a.t == b.t)
        throw InputError(track.file, b.line,
                         "track '" + track.name + "' has two rows at t = " +
                             std::to_string(b.t) + " s (the other is line " +
                             std::to_string(a.line) + "); each time may appear once per track");
    }
    // Split where detections are further apart than max_gap_s; misses inside the gap go.
    // Parts are index ranges; a track without a gap is moved whole, not copied.
    std::vector<std::pair<size_t, size_t>> parts;
    size_t part_begin = 0;
    double last_seen = NAN;
    for (size_t i = 0; i < steps.size(); ++i) {
      if (!steps[i].present) continue;
      if (!std::isnan(last_seen) && steps[i].t - last_seen > max_gap_s) {
        parts.push_back({part_begin, i});
        part_begin = i;
      }
      last_seen = steps[i].t;
    }
    parts.push_back({part_begin, steps.size()});
    int number = 1;
    for (auto [begin, end] : parts) {
      trim(steps, &begin, &end);
      if (begin == end) continue;
      Track t;
      t.file = track.file;
      t.name = number == 1 ? track.name : track.name + "#" + std::to_string(number);
      if (parts.size() == 1 && begin == 0 && end == steps.size()) {
        t.steps = std::move(steps);
      } else {
        t.steps.assign(steps.begin() + static_cast<std::ptrdiff_t>(begin),
                       steps.begin() + static_cast<std::ptrdiff_t>(end));
      }
      out.tracks.push_back(std::move(t));
      ++number;
    }
  }
  return out;
}

}  // namespace tether::fit
