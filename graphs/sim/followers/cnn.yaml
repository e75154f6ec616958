# The stereo-CNN follower (paper 2) for the simulated scenarios: graphs/stereo_cnn_follow.yaml
# without its camera and base driver. A scenario file (graphs/sim/*_cnn.yaml) includes it and
# adds the `sim` node (a fixed stereo camera on the base, and the base), the scorer and the
# video writer. The sim's wheel odometry (with its error) replaces odometry_integrator.
nodes:
  depth:
    plugin: stereo_depth
    # Half resolution: the follower needs the person's depth, not fine detail, and it keeps a
    # frame's depth near 4 ms here.
    params: {algorithm: sgbm, num_disparities: 32, scale: 0.5, roi: true, roi_margin: 32}
  trk:
    plugin: cnn_tracker
    # The person's box in the first frame: 1.5 m ahead of the camera (1.2 m up, 90 deg field
    # of view, 640x480).
    # A whole-body box holds background between the arms and the legs: the depth gate asks
    # for 30% of a window at the person's depth rather than the paper's 70% of a tight box.
    # Half-resolution depth at 5 m is good to about +-0.6 m (z^2 / (f B) per pixel of
    # disparity): the gate widens as 0.03 z^2 beyond the paper's 0.25 m.
    params: {model: rgbd, lockstep: true, init_box: [255, 113, 130, 367], depth_fraction: 0.3,
             depth_tolerance_quadratic: 0.03}
  sup:
    plugin: follow_supervisor
    params: {distance: 1.5, kp_distance: 2.0, ki_distance: 0.1, max_linear: 1.5, max_reverse: 0.3,
             max_angular: 1.2,
             lost_timeout: 0.5, history: 100, hfov_deg: 90, path_speed: 1.0}
edges:
  - sim.pair -> depth.pair
  - sim.image -> trk.image
  - depth.depth -> trk.depth
  - {from: trk.window, to: depth.window, delayed: true}
  - trk.target -> sup.target
  - depth.depth -> sup.depth
  - sim.odom -> sup.odometry
  - {from: sup.command, to: sim.cmd_vel, delayed: true}
  - sim.state -> score.state
  - sim.truth -> score.truth
  - trk.target -> score.target
  - sup.state -> score.follower
  - sim.image -> video.image
  - trk.target -> video.target
  - trk.window -> video.window
  - sim.truth -> video.truth
