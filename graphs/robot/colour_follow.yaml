# The colour follower on the robot of paper 1: a camera (V4L2), a Sony EVI-D31 pan/tilt head
# over VISCA and a Pioneer base over P2OS. The same follower as graphs/sim/followers/colour.yaml
# with the paper's gentler gains and speeds; only the source and the drivers differ from the
# simulated scenarios (docs/hardware.md: wiring, `tether hw probe` to check it first).
#
#   tether hw probe visca --device /dev/ttyUSB0 && tether hw probe p2os --device /dev/ttyUSB1
#   tether run graphs/robot/colour_follow.yaml --set "det.init_box=[x,y,w,h]"
description: camera -> colour tracking -> EVI-D31 head (VISCA) and Pioneer base (P2OS)
nodes:
  cam:
    plugin: video_source
    params: {path: /dev/video0, width: 640, height: 480, fps: 30}
  det:
    plugin: colour_person_detector
    params: {init_box: [280, 120, 80, 300]}   # person standing in front of the robot
  kf:
    plugin: kalman_cv
    params: {q: [2000, 2000], r: [9, 9], window_scale: 2.0, max_misses: 5}
  head:
    plugin: pan_tilt_pd
    params: {kp_pan: 1.5, kd_pan: 0.05, kp_tilt: 1.5, kd_tilt: 0.05, hfov_deg: 48.8,
             vfov_deg: 37.6, max_pan_rate: 1.4, max_tilt_rate: 0.87}
  rotation:
    plugin: base_rotation
    params: {kp: 0.8, ki: 0.1, max_angular: 0.8, max_angular_accel: 1.5}
  speed:
    plugin: face_area_speed
    params: {kp: 0.5, ki: 0.05, ref_area: 0, max_linear: 0.25, max_linear_accel: 0.5}
  base_cmd: {plugin: velocity_mux}
  ptz:
    plugin: visca_ptz
    params: {device: /dev/ttyUSB0, max_pan_rate: 1.4, max_tilt_rate: 0.87}
  base:
    plugin: p2os_base
    params: {device: /dev/ttyUSB1, max_linear: 0.5, max_angular: 1.0}
edges:
  - cam.image -> det.image
  - det.target -> kf.measurement
  - {from: kf.window, to: det.window, delayed: true}
  - kf.target -> head.target
  - cam.image -> head.image
  - {from: ptz.state, to: head.state, delayed: true}
  - head.command -> rotation.pan
  - kf.target -> speed.target
  - speed.command -> base_cmd.linear
  - rotation.command -> base_cmd.angular
  - head.command -> ptz.command
  - base_cmd.command -> base.command
