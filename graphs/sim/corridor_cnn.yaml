# A 62 m corridor walk with two stops.
# The stereo-CNN follower (followers/cnn.yaml) closed loop in the simulated world
# worlds/corridor.yaml. The sim node stands in for the stereo camera and the base (p2os_base) and
# takes the base commands back. Its camera balances white and exposure as a real one does (0.5 s).
#
#   tether run graphs/sim/corridor_cnn.yaml --deterministic
#
# The last stdout line is the JSON summary (sim_score); output/sim/corridor_cnn.avi is the camera
# view with the track drawn, output/sim/corridor_cnn.png the top-down paths (orange where the robot
# replicated the person's path) and output/sim/corridor_cnn_distance.png the distance over time.
description: simulated corridor -> stereo depth + CNN tracker -> follow supervisor -> base commands back to the sim
include: [followers/cnn.yaml]
nodes:
  sim:
    plugin: sim_world
    params: {world: graphs/sim/worlds/corridor.yaml, width: 640, height: 480, fps: 15, seed: 1,
             camera_height: 1.2, hfov_deg: 90, stereo: true, baseline: 0.12, max_speed: 1.6,
             auto_exposure_s: 0.5, exposure_compensation: 1.0}
  score:
    plugin: sim_score
    params: {follower: cnn, distance: 1.5, world: graphs/sim/worlds/corridor.yaml,
             plot: output/sim/corridor_cnn.png}
  video:
    plugin: overlay_video_writer
    params: {path: output/sim/corridor_cnn.avi, fps: 15}
