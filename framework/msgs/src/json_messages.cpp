#include "tether/json_messages.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace tether::msgs {

using nlohmann::json;

namespace {

// nlohmann writes doubles in their shortest round-trip form, but NaN and infinities as null.
json num(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "NaN";
  return v > 0 ? "Infinity" : "-Infinity";
}

const json& field(const json& j, const char* name) {
  if (!j.is_object()) throw CodecError(std::string("expected an object holding '") + name + "'");
  auto it = j.find(name);
  if (it == j.end()) throw CodecError(std::string("missing field '") + name + "'");
  return *it;
}

double get_num(const json& j, const char* name) {
  const json& v = field(j, name);
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) {
    const std::string& s = v.get_ref<const std::string&>();
    if (s == "NaN") return std::numeric_limits<double>::quiet_NaN();
    if (s == "Infinity") return std::numeric_limits<double>::infinity();
    if (s == "-Infinity") return -std::numeric_limits<double>::infinity();
  }
  throw CodecError(std::string("field '") + name + "' is not a number: " + v.dump());
}

double as_num(const json& v, const char* what) {
  json wrap = {{"v", v}};
  try {
    return get_num(wrap, "v");
  } catch (const CodecError&) {
    throw CodecError(std::string(what) + " is not a number: " + v.dump());
  }
}

bool get_bool(const json& j, const char* name) {
  const json& v = field(j, name);
  if (!v.is_boolean()) throw CodecError(std::string("field '") + name + "' is not a boolean");
  return v.get<bool>();
}

int64_t get_int(const json& j, const char* name) {
  const json& v = field(j, name);
  if (!v.is_number_integer()) throw CodecError(std::string("field '") + name + "' is not an integer");
  return v.get<int64_t>();
}

json rect_json(const cv::Rect2d& r) {
  return {{"x", num(r.x)}, {"y", num(r.y)}, {"width", num(r.width)}, {"height", num(r.height)}};
}

cv::Rect2d rect_from(const json& j, const char* name) {
  const json& r = field(j, name);
  return {get_num(r, "x"), get_num(r, "y"), get_num(r, "width"), get_num(r, "height")};
}

json vec3(double x, double y, double z) { return {{"x", num(x)}, {"y", num(y)}, {"z", num(z)}}; }

}  // namespace

json time_to_json(int64_t stamp_ns) {
  if (stamp_ns < 0)
    throw CodecError("stamp " + std::to_string(stamp_ns) + " ns is before the epoch");
  return {{"sec", stamp_ns / 1'000'000'000}, {"nsec", stamp_ns % 1'000'000'000}};
}

int64_t time_from_json(const json& j) {
  const int64_t sec = get_int(j, "sec"), nsec = get_int(j, "nsec");
  if (sec < 0 || nsec < 0 || nsec > 999'999'999)
    throw CodecError("time {sec: " + std::to_string(sec) + ", nsec: " + std::to_string(nsec) +
                     "} out of range");
  return sec * 1'000'000'000 + nsec;
}

json to_json(const Target& m, int64_t stamp_ns) {
  return {{"timestamp", time_to_json(stamp_ns)},
          {"present", m.present},
          {"center", {{"x", num(m.center.x)}, {"y", num(m.center.y)}}},
          {"area", num(m.area)},
          {"box", rect_json(m.box)},
          {"confidence", num(m.confidence)},
          {"depth_m", num(m.depth_m)},
          {"id", m.id}};
}

Target target_from_json(const json& j) {
  Target m;
  m.present = get_bool(j, "present");
  const json& c = field(j, "center");
  m.center = {get_num(c, "x"), get_num(c, "y")};
  m.area = get_num(j, "area");
  m.box = rect_from(j, "box");
  m.confidence = get_num(j, "confidence");
  m.depth_m = get_num(j, "depth_m");
  m.id = static_cast<int>(get_int(j, "id"));
  return m;
}

json to_json(const GroundTruth& m, int64_t stamp_ns) {
  return {{"timestamp", time_to_json(stamp_ns)},
          {"present", m.present},
          {"box", rect_json(m.box)},
          {"center", {{"x", num(m.center.x)}, {"y", num(m.center.y)}}},
          {"area", num(m.area)},
          {"frame", m.frame}};
}

GroundTruth ground_truth_from_json(const json& j) {
  GroundTruth m;
  m.present = get_bool(j, "present");
  m.box = rect_from(j, "box");
  const json& c = field(j, "center");
  m.center = {get_num(c, "x"), get_num(c, "y")};
  m.area = get_num(j, "area");
  m.frame = static_cast<int>(get_int(j, "frame"));
  return m;
}

json to_json(const Window& m, int64_t stamp_ns) {
  return {{"timestamp", time_to_json(stamp_ns)},
          {"box", rect_json(m.box)},
          {"full_frame", m.full_frame}};
}

Window window_from_json(const json& j) {
  Window m;
  m.box = rect_from(j, "box");
  m.full_frame = get_bool(j, "full_frame");
  return m;
}

json to_json(const StateEstimate& m, int64_t stamp_ns) {
  json x = json::array(), P = json::array();
  for (Eigen::Index i = 0; i < m.x.size(); ++i) x.push_back(num(m.x(i)));
  for (Eigen::Index r = 0; r < m.P.rows(); ++r) {
    json row = json::array();
    for (Eigen::Index c = 0; c < m.P.cols(); ++c) row.push_back(num(m.P(r, c)));
    P.push_back(std::move(row));
  }
  return {{"timestamp", time_to_json(stamp_ns)},
          {"x", std::move(x)},
          {"P", std::move(P)},
          {"labels", m.labels},
          {"predicted_only", m.predicted_only}};
}

StateEstimate state_estimate_from_json(const json& j) {
  StateEstimate m;
  const json& x = field(j, "x");
  const json& P = field(j, "P");
  if (!x.is_array() || !P.is_array()) throw CodecError("fields 'x' and 'P' must be arrays");
  m.x.resize(static_cast<Eigen::Index>(x.size()));
  for (size_t i = 0; i < x.size(); ++i) m.x(static_cast<Eigen::Index>(i)) = as_num(x[i], "x entry");
  const size_t cols = P.empty() ? 0 : P[0].size();
  m.P.resize(static_cast<Eigen::Index>(P.size()), static_cast<Eigen::Index>(cols));
  for (size_t r = 0; r < P.size(); ++r) {
    if (!P[r].is_array() || P[r].size() != cols)
      throw CodecError("field 'P' row " + std::to_string(r) + " does not have " +
                       std::to_string(cols) + " entries");
    for (size_t c = 0; c < cols; ++c)
      m.P(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = as_num(P[r][c], "P entry");
  }
  const json& labels = field(j, "labels");
  if (!labels.is_array()) throw CodecError("field 'labels' must be an array of strings");
  for (const json& l : labels) {
    if (!l.is_string()) throw CodecError("field 'labels' must be an array of strings");
    m.labels.push_back(l.get<std::string>());
  }
  m.predicted_only = get_bool(j, "predicted_only");
  return m;
}

json to_json(const VelocityCommand& m, int64_t stamp_ns) {
  return {{"timestamp", time_to_json(stamp_ns)},
          {"linear", num(m.linear)},
          {"angular", num(m.angular)}};
}

VelocityCommand velocity_from_json(const json& j) {
  return {get_num(j, "linear"), get_num(j, "angular")};
}

json to_json(const PanTiltCommand& m, int64_t stamp_ns) {
  return {{"timestamp", time_to_json(stamp_ns)}, {"pan", num(m.pan)},
          {"tilt", num(m.tilt)},                 {"pan_rate", num(m.pan_rate)},
          {"tilt_rate", num(m.tilt_rate)},       {"rates", m.rates}};
}

PanTiltCommand pan_tilt_from_json(const json& j) {
  PanTiltCommand m;
  m.pan = get_num(j, "pan");
  m.tilt = get_num(j, "tilt");
  m.pan_rate = get_num(j, "pan_rate");
  m.tilt_rate = get_num(j, "tilt_rate");
  m.rates = get_bool(j, "rates");
  return m;
}

json to_json(const CameraInfo& m, int64_t stamp_ns) {
  json d = json::array();
  for (double v : m.distortion) d.push_back(num(v));
  return {{"timestamp", time_to_json(stamp_ns)},
          {"frame_id", m.frame_id},
          {"width", m.width},
          {"height", m.height},
          {"fx", num(m.fx)},
          {"fy", num(m.fy)},
          {"cx", num(m.cx)},
          {"cy", num(m.cy)},
          {"distortion", d}};
}

CameraInfo camera_info_from_json(const json& j) {
  CameraInfo m;
  const json& frame = field(j, "frame_id");
  if (!frame.is_string()) throw CodecError("field 'frame_id' is not a string");
  m.frame_id = frame.get<std::string>();
  const int64_t w = get_int(j, "width"), h = get_int(j, "height");
  if (w < 0 || h < 0 || w > std::numeric_limits<int>::max() || h > std::numeric_limits<int>::max())
    throw CodecError("camera size " + std::to_string(w) + "x" + std::to_string(h) +
                     " is out of range");
  m.width = static_cast<int>(w);
  m.height = static_cast<int>(h);
  m.fx = get_num(j, "fx");
  m.fy = get_num(j, "fy");
  m.cx = get_num(j, "cx");
  m.cy = get_num(j, "cy");
  const json& d = field(j, "distortion");
  if (!d.is_array()) throw CodecError("field 'distortion' is not an array");
  for (const json& v : d) m.distortion.push_back(as_num(v, "an element of 'distortion'"));
  return m;
}

json to_json(const OdometryPose& m, int64_t stamp_ns) {
  // A rotation about z by theta: q = (0, 0, sin(theta/2), cos(theta/2)).
  char theta[32];
  std::snprintf(theta, sizeof theta, "%.17g", m.theta);
  return {{"timestamp", time_to_json(stamp_ns)},
          {"frame_id", "odom"},
          {"body_frame_id", "base_link"},
          {"pose",
           {{"position", vec3(m.x, m.y, 0)},
            {"orientation",
             {{"x", 0.0}, {"y", 0.0}, {"z", num(std::sin(m.theta / 2))}, {"w", num(std::cos(m.theta / 2))}}}}},
          {"linear_velocity", vec3(m.linear, 0, 0)},
          {"angular_velocity", vec3(0, 0, m.angular)},
          {"metadata", json::array({{{"key", "theta"}, {"value", theta}}})}};
}

OdometryPose odometry_from_json(const json& j) {
  OdometryPose m;
  const json& pose = field(j, "pose");
  const json& p = field(pose, "position");
  const json& q = field(pose, "orientation");
  m.x = get_num(p, "x");
  m.y = get_num(p, "y");
  m.theta = 2 * std::atan2(get_num(q, "z"), get_num(q, "w"));
  auto meta = j.find("metadata");
  if (meta != j.end() && meta->is_array())
    for (const json& kv : *meta)
      if (kv.is_object() && kv.value("key", "") == "theta" && kv.contains("value") &&
          kv["value"].is_string())
        m.theta = std::strtod(kv["value"].get<std::string>().c_str(), nullptr);
  if (j.contains("linear_velocity")) m.linear = get_num(field(j, "linear_velocity"), "x");
  if (j.contains("angular_velocity")) m.angular = get_num(field(j, "angular_velocity"), "z");
  return m;
}

namespace {
const char* const kFollowModes[] = {"following", "replicating", "searching", "stopped"};
}  // namespace

json to_json(const FollowerState& m, int64_t stamp_ns) {
  const int id = static_cast<int>(m.mode);
  if (id < 0 || id > 3) throw CodecError("FollowerState mode " + std::to_string(id) + " is unknown");
  return {{"timestamp", time_to_json(stamp_ns)},
          {"mode", kFollowModes[id]},
          {"mode_id", id},
          {"target_visible", m.target_visible},
          {"unseen_s", num(m.unseen_s)},
          {"target_known", m.target_known},
          {"target_x", num(m.target_x)},
          {"target_y", num(m.target_y)},
          {"path_points", m.path_points},
          {"path_index", m.path_index},
          {"searched_rad", num(m.searched_rad)}};
}

FollowerState follower_state_from_json(const json& j) {
  FollowerState m;
  const json& mode = field(j, "mode");
  if (!mode.is_string()) throw CodecError("field 'mode' is not a string");
  bool known = false;
  for (int i = 0; i < 4; ++i)
    if (mode.get_ref<const std::string&>() == kFollowModes[i])
      m.mode = static_cast<FollowMode>(i), known = true;
  if (!known)
    throw CodecError("field 'mode' is " + mode.dump() +
                     ", not following, replicating, searching or stopped");
  m.target_visible = get_bool(j, "target_visible");
  m.unseen_s = get_num(j, "unseen_s");
  m.target_known = get_bool(j, "target_known");
  m.target_x = get_num(j, "target_x");
  m.target_y = get_num(j, "target_y");
  m.path_points = static_cast<int>(get_int(j, "path_points"));
  m.path_index = static_cast<int>(get_int(j, "path_index"));
  m.searched_rad = get_num(j, "searched_rad");
  return m;
}

json to_json(const Path2D& m, int64_t stamp_ns) {
  json points = json::array();
  for (const cv::Point2d& p : m.points) points.push_back({{"x", num(p.x)}, {"y", num(p.y)}});
  return {{"timestamp", time_to_json(stamp_ns)},
          {"frame_id", m.frame_id},
          {"points", std::move(points)}};
}

Path2D path_from_json(const json& j) {
  Path2D m;
  const json& frame = field(j, "frame_id");
  if (!frame.is_string()) throw CodecError("field 'frame_id' is not a string");
  m.frame_id = frame.get<std::string>();
  const json& points = field(j, "points");
  if (!points.is_array()) throw CodecError("field 'points' must be an array");
  for (const json& p : points) m.points.push_back({get_num(p, "x"), get_num(p, "y")});
  return m;
}

json to_json(const SonarScan& m, int64_t stamp_ns) {
  const size_t n = m.ranges.size();
  if (m.x.size() != n || m.y.size() != n || m.heading.size() != n || m.updated.size() != n)
    throw CodecError("SonarScan of " + std::to_string(n) +
                     " ranges has poses or updated flags of another length");
  json sonars = json::array();
  for (size_t i = 0; i < n; ++i)
    sonars.push_back({{"range", num(m.ranges[i])},
                      {"x", num(m.x[i])},
                      {"y", num(m.y[i])},
                      {"heading", num(m.heading[i])},
                      {"updated", bool(m.updated[i])}});
  return {{"timestamp", time_to_json(stamp_ns)},
          {"frame_id", m.frame_id},
          {"max_range", num(m.max_range)},
          {"sonars", std::move(sonars)}};
}

SonarScan sonar_scan_from_json(const json& j) {
  SonarScan m;
  const json& frame = field(j, "frame_id");
  if (!frame.is_string()) throw CodecError("field 'frame_id' is not a string");
  m.frame_id = frame.get<std::string>();
  m.max_range = get_num(j, "max_range");
  const json& sonars = field(j, "sonars");
  if (!sonars.is_array()) throw CodecError("field 'sonars' must be an array");
  for (const json& s : sonars) {
    m.ranges.push_back(get_num(s, "range"));
    m.x.push_back(get_num(s, "x"));
    m.y.push_back(get_num(s, "y"));
    m.heading.push_back(get_num(s, "heading"));
    m.updated.push_back(get_bool(s, "updated"));
  }
  return m;
}

}  // namespace tether::msgs
