# Records a colour-tracking run as a rosbag2 bag (docs/recording.md, profile ros2): the frames
# as sensor_msgs/msg/Image, the detector's measurements and the filtered targets as
# vision_msgs/msg/Detection2D, the filter state as tether_msgs/msg/StateEstimate, in
# output/colour_track_bag/ (metadata.yaml + colour_track_bag_0.mcap, zstd chunks). Read it with
# `ros2 bag info` / `ros2 bag play`, or here:
#
#   tether run graphs/record_ros2_bag.yaml --deterministic --set src.max_frames=100
#   tether log info output/colour_track_bag
#   tether run graphs/replay_kalman.yaml --deterministic --set play.path=output/colour_track_bag
include: [colour_track_video.yaml]
nodes:
  rec:
    plugin: mcap_recorder
    params:
      profile: ros2
      path: output/colour_track_bag
      frame_id: camera
      topics: [/camera/image_raw, /measurement, /person, /estimate]
edges:
  - src.image -> rec.in0
  - det.target -> rec.in1
  - kf.target -> rec.in2
  - kf.estimate -> rec.in3
