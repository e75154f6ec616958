// The parameters pi_follow and follow_supervisor share: the PI following gains and limits
// (PiFollowConfig, with the gains file's `distance`/`column` sections), and the camera model
// that gives Xmid and the bearing (parameters, or the camera info of an optional depth input).
#pragma once

#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include <cmath>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include "control_laws.hpp"
#include "pi_follow_law.hpp"
#include "target_localisation.hpp"

namespace tether::control {

/// PiFollowConfig as node parameters; gains and limits are dynamic (`retune` is called).
struct FollowParams {
  PiFollowConfig c;
  std::string gains_file;
  std::optional<GainsFile> file;  ///< read (and checked) when declared

  void declare(Spec& s, const std::string& plugin, const std::function<void()>& retune) {
    s.param("kp_distance", &c.kp_distance, 0.6, "Kp of eq. 2, (m/s) per m of depth error")
        .on_change(retune);
    s.param("ki_distance", &c.ki_distance, 0.05, "Ki of eq. 2, (m/s)/(m s)").on_change(retune);
    s.param("kp_column", &c.kp_column, 0.003,
            "Kp' of eq. 3, (rad/s) per px of (Xmid - x): right of centre turns right")
        .on_change(retune);
    s.param("ki_column", &c.ki_column, 0.0005, "Ki' of eq. 3, (rad/s)/(px s)").on_change(retune);
    s.param("gains_file", &gains_file, "",
            "gains YAML: its 'distance' and 'column' sections override kp/ki_distance and "
            "kp/ki_column (a later run-time change applies on top)");
    s.param("distance", &c.distance, 1.0, "distance D kept to the target, m (paper: 1.0)")
        .range(0, 20)
        .on_change(retune);
    s.param("deadband_m", &c.deadband_m, 0.05, "depth errors smaller than this: no correction")
        .range(0, 5)
        .on_change(retune);
    s.param("deadband_px", &c.deadband_px, 10.0, "column errors smaller than this: no turn")
        .range(0, 1000)
        .on_change(retune);
    s.param("max_linear", &c.max_linear, 1.0, "forward speed limit, m/s (paper: up to 1.0)")
        .min(0)
        .on_change(retune);
    s.param("max_reverse", &c.max_reverse, 0.0, "backward speed limit, m/s (0: never reverse)")
        .min(0)
        .on_change(retune);
    s.param("max_linear_accel", &c.max_linear_accel, 0.8, "acceleration limit, m/s^2")
        .min(0)
        .on_change(retune);
    s.param("max_angular", &c.max_angular, 1.2, "turn-rate limit, rad/s").min(0).on_change(retune);
    s.param("max_angular_accel", &c.max_angular_accel, 3.0, "turn acceleration limit, rad/s^2")
        .min(0)
        .on_change(retune);
    if (const std::string f = s.config<std::string>("gains_file", ""); !f.empty())
      file = load(f, plugin);
  }

  /// The file's gains replace the parameters' (call in start()).
  void apply_file(const std::string& plugin) {
    if (gains_file.empty()) return;
    const GainsFile g = file ? *file : load(gains_file, plugin);
    c.kp_distance = g.distance.kp, c.ki_distance = g.distance.ki;
    c.kp_column = g.column.kp, c.ki_column = g.column.ki;
  }

  static GainsFile load(const std::string& f, const std::string& plugin) {
    GainsFile g = GainsFile::load_yaml(f);
    if (!g.distance.present || !g.column.present)
      throw std::runtime_error(f + ": " + plugin +
                               " needs the 'distance: {kp, ki}' and 'column: {kp, ki}' sections");
    return g;
  }
};

/// The camera model from parameters, replaced by the camera info of the optional `depth`
/// input once one arrives with a focal length.
struct CameraParams {
  int image_width = 640;
  double hfov_deg = 90, fx = 0, cx = 0, forward_m = 0;
  std::string depth_kind = "optical_axis";
  Input<DepthImage> depth;

  void declare(Spec& s) {
    depth = s.input<DepthImage>("depth",
                                "depth map whose camera info (fx, cx) overrides the "
                                "camera parameters; its pixels are not read")
                .latest()
                .optional();
    s.param("image_width", &image_width, 640, "image width, px: Xmid = width/2 when cx is 0")
        .range(1, 100000);
    s.param("cx", &cx, 0.0, "principal point column (Xmid), px; 0: image_width/2").min(0);
    s.param("fx", &fx, 0.0, "focal length, px; 0: from hfov_deg").min(0);
    s.param("hfov_deg", &hfov_deg, 90.0, "horizontal field of view when fx is 0 (ZED: ~90)")
        .range(1, 179);
    s.param("camera_forward", &forward_m, 0.0, "camera ahead of the base's origin, m");
    s.param("depth_kind", &depth_kind, "optical_axis",
            "optical_axis: depth is Z (stereo maps), point (Z, -Z tan b); range: distance "
            "along the ray, point (d cos b, -d sin b)")
        .choices({"optical_axis", "range"});
  }

  CameraModel model(Context& ctx) const {
    CameraModel m;
    m.cx = cx > 0 ? cx : image_width / 2.0;
    m.fx = fx > 0 ? fx : (image_width / 2.0) / std::tan(hfov_deg * M_PI / 360);
    m.forward_m = forward_m;
    m.depth = depth_kind == "range" ? DepthKind::Range : DepthKind::OpticalAxis;
    if (auto d = ctx.get(depth); d && d->camera.fx > 0 && std::isfinite(d->camera.fx)) {
      m.fx = d->camera.fx;
      m.cx = d->camera.cx > 0 ? d->camera.cx : d->camera.width / 2.0;
    }
    return m;
  }
};

}  // namespace tether::control
