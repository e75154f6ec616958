// Position tracks for fitting the constant-velocity Kalman model: timed 2-D detections, with
// missed detections kept (they lengthen the prediction step), grouped per tracked object.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

namespace tether::fit {

/// Bad input data: the message starts with `FILE:LINE:` (line 0 when it concerns the whole
/// file) and says what to fix. The CLI turns it into exit code 2.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, int line, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::string file_;
  int line_;
};

/// Largest |value| the fits take (positions, times, commands, responses): beyond it the
/// likelihood's products (variances of squares, determinants) overflow a double. Readers refuse
/// larger values with FILE:LINE and the column.
constexpr double kMaxFitMagnitude = 1e50;

/// One time step of a track: a detection at `t` seconds, or a miss (`present` false).
struct Detection {
  double t = 0;
  Eigen::Vector2d z = Eigen::Vector2d::Zero();
  bool present = true;
  int line = 0;  ///< where it came from, for error messages
};

/// The detections of one object, in increasing time.
struct Track {
  std::string name;  ///< "FILE:ID", or "FILE:ID#2" for the second part of a split track
  std::string file;
  std::vector<Detection> steps;

  int detections() const;
};

struct TrackSet {
  std::vector<Track> tracks;

  int detections() const;
  int steps() const;
  void append(TrackSet other);
};

/// Sorts each track by time, rejects equal stamps, and splits a track where the time between
/// consecutive steps exceeds `max_gap_s` (the kalman_cv plugin restarts there too).
/// Throws InputError naming the file and lines of the offending rows.
TrackSet normalise_tracks(TrackSet raw, double max_gap_s);

}  // namespace tether::fit
