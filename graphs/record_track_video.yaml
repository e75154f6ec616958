# Records a colour-tracking run to an MCAP log (docs/recording.md): the frames (JPEG), the
# detector's measurements, the filtered targets, the filter state and the search windows.
# Open the log in Foxglove, list it with `tether log info`, replay it with
# graphs/replay_kalman.yaml, or fit the Kalman noise from its measurement stream:
#
#   tether run graphs/record_track_video.yaml --deterministic
#   tether log info output/colour_track.mcap
#   tether fit kalman output/colour_track.mcap --out output/kalman_fitted.yaml
include: [colour_track_video.yaml]
nodes:
  rec:
    plugin: mcap_recorder
    params:
      path: output/colour_track.mcap
      image_format: jpeg
      topics: [/camera, /measurement, /target, /estimate, /window]
edges:
  - src.image -> rec.in0
  - det.target -> rec.in1
  - kf.target -> rec.in2
  - kf.estimate -> rec.in3
  - kf.window -> rec.in4
