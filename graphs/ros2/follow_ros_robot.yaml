# The colour follower (paper 1) for a ROS 2 robot: the images come from the robot's camera
# driver on /camera/image_raw (sensor_msgs/msg/Image: bgr8, rgb8, mono8 or mono16; the
# sensor-data QoS camera drivers publish with), the base command goes to /cmd_vel
# (geometry_msgs/msg/Twist, as a ROS base driver takes it), and the followed person to /person
# (vision_msgs/msg/Detection2D) for RViz or the robot's own nodes. Without a pan/tilt head the
# camera is fixed: the head law runs on a virtual head (its pan rate is the base's turn
# command, as graphs/colour_follow.yaml's base_rotation reads it).
#
#   tether run graphs/ros2/follow_ros_robot.yaml --set "det.init_box=[x,y,w,h]"
#   # beside it, in a ROS 2 shell: ros2 topic echo /cmd_vel
#
# The box is the person in the first frame received. ROS_DOMAIN_ID picks the domain.
description: /camera/image_raw -> colour tracking -> /cmd_vel (and /person)
nodes:
  camera:
    plugin: ros2_subscriber
    params: {topic: /camera/image_raw, type: sensor_msgs/msg/Image, as: Image, qos: sensor_data}
  det:
    plugin: colour_person_detector
    params: {init_box: [280, 120, 80, 300]}   # person standing in front of the robot
  kf:
    plugin: kalman_cv
    params: {q: [2000, 2000], r: [9, 9], window_scale: 1.5, max_misses: 5}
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
  cmd_vel:
    plugin: ros2_publisher
    params: {topic: /cmd_vel, type: geometry_msgs/msg/Twist, qos: default}
  person:
    plugin: ros2_publisher
    params: {topic: /person, type: vision_msgs/msg/Detection2D, qos: default, frame_id: camera}
edges:
  - camera.out -> det.image
  - det.target -> kf.measurement
  - {from: kf.window, to: det.window, delayed: true}
  - kf.target -> head.target
  - camera.out -> head.image
  - head.command -> rotation.pan
  - kf.target -> speed.target
  - speed.command -> base_cmd.linear
  - rotation.command -> base_cmd.angular
  - {from: base_cmd.command, to: cmd_vel.in, policy: keep-latest}
  - {from: kf.target, to: person.in, policy: keep-latest}
