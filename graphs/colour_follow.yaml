# Person following with an active camera (the paper, Sec. V-VI): the colour tracker drives
# the camera head with a PD law to keep the face at half the width and 4/5 of the height, the
# base turns to cancel the camera's pan, and the forward speed holds the face area at the
# reference area. Driver plugins come with the hardware issue; until then `command_log`
# nodes stand in for the pan/tilt head and the base and print the commands.
#
#   tether run graphs/colour_follow.yaml --set cam.device=0 --set "det.init_box=[x,y,w,h]"
#   # dry run on the sample video (at its own 768x576 size, where the box is):
#   tether run graphs/colour_follow.yaml --set cam.path=../shared/data/video/vtest.avi \
#     --set cam.width=0 --set cam.height=0 --set "det.init_box=[253,220,30,88]" \
#     --set cam.max_frames=100
description: camera in -> colour tracking -> pan/tilt and base velocity commands out
nodes:
  cam:
    plugin: video_source
    params: {device: 0, width: 640, height: 480, fps: 30}
  det:
    plugin: colour_person_detector
    params: {init_box: [280, 120, 80, 300]}   # person standing in front of the robot
  kf:
    plugin: kalman_cv
    params: {q: [2000, 2000], r: [9, 9], window_scale: 2.0, max_misses: 5}
  head:
    plugin: pan_tilt_pd
    params: {kp_pan: 1.5, kd_pan: 0.05, kp_tilt: 1.5, kd_tilt: 0.05, hfov_deg: 48.8,
             vfov_deg: 37.6, max_pan_rate: 1.4, max_tilt_rate: 0.9}
  rotation:
    plugin: base_rotation
    params: {kp: 0.8, ki: 0.1, max_angular: 0.8, max_angular_accel: 1.5}
  speed:
    plugin: face_area_speed
    params: {kp: 0.5, ki: 0.05, ref_area: 0, max_linear: 0.25, max_linear_accel: 0.5}
  base_cmd:
    plugin: velocity_mux
  head_driver:   # placeholder for the pan/tilt driver (hardware issue)
    plugin: command_log
    params: {every: 10}
  base_driver:   # placeholder for the base driver (hardware issue)
    plugin: command_log
    params: {every: 10}
edges:
  - cam.image -> det.image
  - det.target -> kf.measurement
  - {from: kf.window, to: det.window, delayed: true}
  - kf.target -> head.target
  - cam.image -> head.image
  - head.command -> rotation.pan
  - kf.target -> speed.target
  - speed.command -> base_cmd.linear
  - rotation.command -> base_cmd.angular
  - head.command -> head_driver.command
  - base_cmd.command -> base_driver.command
