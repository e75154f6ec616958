// The parameters every stereo source shares: a calibration file, or the intrinsics and
// baseline of frames that are rectified already.
#pragma once

#include <tether/plugin.hpp>

#include "stereo_calibration.hpp"
#include "stereo_pair_builder.hpp"

namespace tether::stereo {

inline void declare_rig_params(Spec& s, RigParams* rig) {
  s.param("calibration", &rig->calibration, "",
          "OpenCV stereo calibration (YAML/XML: M1 D1 M2 D2 R T, optional image_size; T in "
          "metres): frames are rectified with it and it gives the intrinsics and baseline. "
          "Empty: frames are rectified already and fx, fy, cx, cy, baseline_m describe them");
  s.param("fx", &rig->fx, 0.0, "focal length, px (without calibration; required then)").min(0);
  s.param("fy", &rig->fy, 0.0, "vertical focal length, px (0: fx)").min(0);
  s.param("cx", &rig->cx, -1.0, "principal point x, px (< 0: image centre)");
  s.param("cy", &rig->cy, -1.0, "principal point y, px (< 0: image centre)");
  s.param("baseline_m", &rig->baseline_m, 0.0,
          "distance between the cameras, m (without calibration; required then)")
      .min(0);
  // Read here, not only in start(): `tether check` then reports a missing or malformed file
  // with the key at fault before anything runs.
  const std::string calibration = s.config<std::string>("calibration", "");
  if (!calibration.empty()) StereoCalibration::load(calibration);
}

/// Every stereo source sends the pair and, for trackers that take an Image, its left image.
inline void send_pair(Context& ctx, const Output<StereoPair>& pair_out,
                      const Output<Image>& left_out, StereoPair pair) {
  Image left = pair.left;
  ctx.send(pair_out, std::move(pair));
  ctx.send(left_out, std::move(left));
}

}  // namespace tether::stereo
