# Two 90-degree corners: the person leaves the camera's view round each until the head and base turn after them.
# The colour follower (followers/colour.yaml) closed loop in the simulated world
# worlds/corners.yaml. The sim node stands in for the camera, the pan/tilt head (visca_ptz) and
# the base (p2os_base) and takes their commands back.
#
#   tether run graphs/sim/corners_colour.yaml --deterministic
#
# The last stdout line is the JSON summary (sim_score); output/sim/corners_colour.avi is the camera
# view with the track drawn, output/sim/corners_colour.png the top-down paths and
# output/sim/corners_colour_distance.png the distance over time.
description: simulated corners -> colour follower -> head and base commands back to the sim
include: [followers/colour.yaml]
nodes:
  sim:
    plugin: sim_world
    params: {world: graphs/sim/worlds/corners.yaml, width: 640, height: 480, fps: 15, seed: 1,
             camera_height: 1.4, max_speed: 1.6,
             auto_exposure_s: 0.5, exposure_compensation: 1.0}
  score:
    plugin: sim_score
    params: {follower: colour, distance: 1.5, world: graphs/sim/worlds/corners.yaml,
             plot: output/sim/corners_colour.png}
  video:
    plugin: overlay_video_writer
    params: {path: output/sim/corners_colour.avi, fps: 15}
