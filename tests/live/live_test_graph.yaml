# The live view's test graph (tests/live): generated frames paced in real time (15 fps, long
# enough for every client to connect, subscribe and look), the colour tracker, the Kalman
# filter with its search window fed back, and the camera head; nothing written to disk.
# The tests stop it with SIGINT.
nodes:
  frames:
    plugin: synthetic_person
    params: {width: 320, height: 240, frames: 4500, fps: 15, realtime: true, noise: 2}
  det:
    plugin: colour_person_detector
    params: {init_box: [134, 63, 52, 87]}
  kf:
    plugin: kalman_cv
    params: {q: [2000, 2000], r: [9, 9], window_scale: 2.0, max_misses: 5}
  head:
    plugin: pan_tilt_pd
    params: {kp_pan: 1.5, kd_pan: 0.05, kp_tilt: 1.5, kd_tilt: 0.05, hfov_deg: 48.8, vfov_deg: 37.6}
  head_sink: {plugin: null_sink}
  target_sink: {plugin: null_sink}
edges:
  - frames.image -> det.image
  - det.target -> kf.measurement
  - {from: kf.window, to: det.window, delayed: true}
  - kf.target -> head.target
  - frames.image -> head.image
  - head.command -> head_sink.in
  - kf.target -> target_sink.in
