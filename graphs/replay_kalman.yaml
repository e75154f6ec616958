# Replays the measurements of a recorded run (graphs/record_track_video.yaml) through the
# Kalman filter again, e.g. with a fitted model, without re-running the detector:
#
#   tether run graphs/replay_kalman.yaml --deterministic \
#     --set kf.model_file=output/kalman_fitted.yaml
#   # at the recorded speed, or twice as fast: --set play.rate=1 / play.rate=2 (no --deterministic)
description: MCAP log measurements -> kalman_cv -> target CSV and a new log
nodes:
  play:
    plugin: mcap_player
    params: {path: output/colour_track.mcap, target_topic: /measurement, rate: 0}
  kf:
    plugin: kalman_cv
    params: {q: [2000, 2000], r: [9, 9], window_scale: 2.0, max_misses: 5}
  csv:
    plugin: target_csv_writer
    params: {path: output/replay_targets.csv}
  rec:
    plugin: mcap_recorder
    params: {path: output/replay_kalman.mcap, topics: "/measurement,/target,/estimate"}
edges:
  - play.target -> kf.measurement
  - kf.target -> csv.target
  - play.target -> rec.in0
  - kf.target -> rec.in1
  - kf.estimate -> rec.in2
