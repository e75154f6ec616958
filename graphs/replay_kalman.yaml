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
    # As in colour_track_video.yaml, so that a replay reproduces the recorded /target exactly;
    # change q/r (or set model_file) to see what another model would have done.
    params: {q: [200, 200], r: [9, 9], window_scale: 1.5, window_sigma: 3, max_misses: 5}
  csv:
    plugin: target_csv_writer
    params: {path: output/replay_targets.csv}
  rec:
    plugin: mcap_recorder
    params: {path: output/replay_kalman.mcap, topics: [/measurement, /target, /estimate]}
edges:
  - play.target -> kf.measurement
  - kf.target -> csv.target
  - play.target -> rec.in0
  - kf.target -> rec.in1
  - kf.estimate -> rec.in2
