# The stereo-CNN person follower ("Integrating Stereo Vision with a CNN Tracker for a
# Person-Following Robot"): a side-by-side stereo camera (a ZED over V4L2), SGBM depth computed
# only inside the tracker's search window, the online CNN tracker on RGB+depth (depth gating),
# PI following on depth and image column, and path replication when the person is lost round
# a corner. Driver plugins come with the hardware issue; until then `command_log` stands in for
# the base and `odometry_integrator` dead-reckons the pose from the commands sent (a real base
# driver sends OdometryPose instead: replace `odom`). The follower's state, path, targets and
# commands are recorded to output/stereo_cnn_follow.mcap.
#
#   tether run graphs/stereo_cnn_follow.yaml --set cam.device=/dev/video0 \
#     --set cam.calibration=zed_calibration.yaml
#   # without a calibration file give the rectified rig: fx (px) and baseline (m)
#   tether run graphs/stereo_cnn_follow.yaml --set cam.fx=350 --set cam.baseline_m=0.12
description: stereo camera in -> ROI depth -> CNN tracker (rgbd) -> PI follow + path replication
nodes:
  cam:
    plugin: stereo_camera
    # ZED at VGA: 2 x 672 x 376 side by side.
    params: {device: /dev/video0, width: 1344, height: 376, fps: 30, fx: 350, baseline_m: 0.12}
  depth:
    plugin: stereo_depth
    params: {algorithm: sgbm, num_disparities: 64, roi: true, roi_margin: 32}
  trk:
    plugin: cnn_tracker
    # No init_box: the person stands in the centre box (init_size of the frame) at start.
    params: {model: rgbd, lockstep: false}
  sup:
    plugin: follow_supervisor
    params: {distance: 1.0, max_linear: 1.0, max_angular: 1.2, lost_timeout: 0.5, history: 100}
  odom:          # placeholder for the base driver's odometry (hardware issue)
    plugin: odometry_integrator
  base_driver:   # placeholder for the base driver (hardware issue)
    plugin: command_log
    params: {every: 10}
  rec:
    plugin: mcap_recorder
    params:
      path: output/stereo_cnn_follow.mcap
      topics: "/target,/window,/follower/state,/follower/path,/cmd_vel,/odom"
edges:
  - cam.pair -> depth.pair
  - cam.left -> trk.image
  - depth.depth -> trk.depth
  - {from: trk.window, to: depth.window, delayed: true}
  - trk.target -> sup.target
  - depth.depth -> sup.depth
  - sup.command -> odom.velocity
  - {from: odom.odometry, to: sup.odometry, delayed: true}
  - sup.command -> base_driver.command
  - trk.target -> rec.in0
  - trk.window -> rec.in1
  - sup.state -> rec.in2
  - sup.path -> rec.in3
  - sup.command -> rec.in4
  - odom.odometry -> rec.in5
