# The default following graph, on generated frames (no camera, no data outside the repository):
# a person walks in front of a cluttered wall; the colour face+shirt tracker follows them, the
# Kalman filter predicts the search window (fed back on a delayed edge), the PD head controller
# and the base controllers turn the track into commands, and everything worth looking at is
# written under output/demo/. Run by `make demo`.
description: generated frames -> colour tracking -> camera and base commands, overlay video, CSVs
nodes:
  frames:
    plugin: synthetic_person
    params: {width: 320, height: 240, frames: 300, fps: 15, realtime: false, noise: 2}
  det:
    plugin: colour_person_detector
    # The person's box in the first generated frame; face and shirt models are fitted from it.
    params: {init_box: [134, 63, 52, 87]}
  kf:
    plugin: kalman_cv
    params: {q: [2000, 2000], r: [9, 9], window_scale: 2.0, max_misses: 5}
  head:
    plugin: pan_tilt_pd
    params: {kp_pan: 1.5, kd_pan: 0.05, kp_tilt: 1.5, kd_tilt: 0.05, hfov_deg: 48.8, vfov_deg: 37.6}
  rotation:
    plugin: base_rotation
    params: {kp: 0.8, ki: 0.1, max_angular: 0.8}
  speed:
    plugin: face_area_speed
    params: {kp: 0.5, ki: 0.05, ref_area: 0, max_linear: 0.25}
  base_cmd: {plugin: velocity_mux}
  overlay:
    plugin: overlay_video_writer
    params: {path: output/demo/overlay.avi, fps: 15}
  targets:
    plugin: target_csv_writer
    params: {path: output/demo/targets.csv}
  head_commands:
    plugin: command_log
    params: {path: output/demo/pan_tilt_commands.csv}
  base_commands:
    plugin: command_log
    params: {path: output/demo/base_commands.csv}
edges:
  - frames.image -> det.image
  - det.target -> kf.measurement
  - {from: kf.window, to: det.window, delayed: true}
  - kf.target -> head.target
  - frames.image -> head.image
  - head.command -> rotation.pan
  - kf.target -> speed.target
  - speed.command -> base_cmd.linear
  - rotation.command -> base_cmd.angular
  - head.command -> head_commands.command
  - base_cmd.command -> base_commands.command
  - frames.image -> overlay.image
  - kf.target -> overlay.target
  - kf.window -> overlay.window
  - frames.truth -> overlay.truth
  - kf.target -> targets.target
