# The colour follower (paper 1) for the simulated scenarios: graphs/colour_follow.yaml without
# its camera and drivers. A scenario file (graphs/sim/*_colour.yaml) includes it and adds the
# `sim` node (camera, head and base in one), the scorer and the video writer.
#
# Tuned in the simulator, whose robot and person move faster than the paper's (person up to
# 1.2 m/s, robot up to 1.6 m/s as a Pioneer 2-DX; the paper drove at 0.25 m/s): the head loop
# is twice the paper's speed so the base's pan-cancelling loop stays the slower one, and the
# speed law has a derivative term (about the relative speed of the person) besides its PI.
nodes:
  det:
    plugin: colour_person_detector
    # The person's box in the first frame: they stand 1.5 m ahead of the camera (at 1.4 m,
    # 48.8 deg field of view, 640x480); the face and shirt models are fitted from it.
    params: {init_box: [176, 62, 288, 418]}
  kf:
    plugin: kalman_cv
    # A search window 1.5x the predicted box: 2x let a look-alike crossing near the person pull
    # the track away (distractor, 1 of 4 seeds lost; 1.5x: none of 4).
    params: {q: [2000, 2000], r: [9, 9], window_scale: 1.5, max_misses: 5}
  head:
    plugin: pan_tilt_pd
    params: {kp_pan: 3.0, kd_pan: 0.05, kp_tilt: 3.0, kd_tilt: 0.05, hfov_deg: 48.8,
             vfov_deg: 37.6, max_pan_rate: 1.4, max_tilt_rate: 0.9}
  rotation:
    plugin: base_rotation
    params: {kp: 1.0, ki: 0.0, max_angular: 0.8, max_angular_accel: 1.5}
  speed:
    plugin: face_area_speed
    params: {kp: 4.0, ki: 0.8, kd: 2.0, ref_area: 0, max_linear: 1.5, max_reverse: 0.3,
             max_linear_accel: 1.0}
  base_cmd: {plugin: velocity_mux}
edges:
  - sim.image -> det.image
  - det.target -> kf.measurement
  - {from: kf.window, to: det.window, delayed: true}
  - kf.target -> head.target
  - sim.image -> head.image
  - sim.head -> head.state
  - head.command -> rotation.pan
  - kf.target -> speed.target
  - speed.command -> base_cmd.linear
  - rotation.command -> base_cmd.angular
  # The commands go back to the simulated head and base as they would to visca_ptz and
  # p2os_base (delayed: they reach the next frame).
  - {from: head.command, to: sim.head_cmd, delayed: true}
  - {from: base_cmd.command, to: sim.cmd_vel, delayed: true}
  - sim.state -> score.state
  - sim.truth -> score.truth
  - kf.target -> score.target
  - sim.image -> video.image
  - kf.target -> video.target
  - kf.window -> video.window
  - sim.truth -> video.truth
