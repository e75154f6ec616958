# A tether camera as a ROS 2 camera driver: the frames as /camera/image_raw
# (sensor_msgs/msg/Image, bgr8) and their intrinsics as /camera/camera_info
# (sensor_msgs/msg/CameraInfo), both stamped with the capture time, frame_id `camera`, with the
# sensor-data QoS camera drivers use (best effort, keep-last 5). `ros2 topic echo
# /camera/camera_info` or `tether ros2 echo /camera/camera_info` shows them; a ROS 2 robot's
# nodes (or graphs/ros2/follow_ros_robot.yaml) read them.
#
#   tether run graphs/ros2/camera_to_ros.yaml                      # camera 0
#   tether run graphs/ros2/camera_to_ros.yaml --set cam.device=-1 \
#     --set cam.path=../shared/data/video/vtest.avi                # a video file instead
description: camera -> /camera/image_raw and /camera/camera_info (ROS 2 over DDS)
nodes:
  cam:
    plugin: video_source
    params: {device: 0, width: 640, height: 480, fps: 30}
  image_pub:
    plugin: ros2_publisher
    params: {topic: /camera/image_raw, type: sensor_msgs/msg/Image, qos: sensor_data,
             frame_id: camera}
  info_pub:
    plugin: ros2_publisher
    params: {topic: /camera/camera_info, type: sensor_msgs/msg/CameraInfo, qos: sensor_data,
             frame_id: camera}
edges:
  - cam.image -> image_pub.in
  - cam.image -> info_pub.in
