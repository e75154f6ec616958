# The corridor scenario (graphs/sim/corridor_colour.yaml) split across two machines: the
# simulated robot (camera, head, base: the sim node), the scorer and the video writer on
# `robot`, the colour follower (../sim/followers/colour.yaml, unchanged) on `laptop`. Each
# edge between them is a DDS topic /tether/corridor_colour/<node>/<port> (docs/ros2.md, "One
# graph across machines"): the camera image and head angles go to the laptop, the head and
# base commands and the target (and the search window, for the video) come back.
#
#   tether run graphs/distributed/corridor_colour.yaml --machine laptop &
#   tether run graphs/distributed/corridor_colour.yaml --machine robot
#
# Start them in either order: each waits for the other before its sources start. The robot's
# last stdout line is the scenario's JSON summary (sim_score), as the sim scenarios print it;
# the laptop ends when the robot's topics go away. `tether run` without --machine runs the
# whole graph in one process, `tether dot --png` draws the two machines.
description: simulated corridor on the robot -> colour follower on the laptop -> commands back
name: corridor_colour
machines: [robot, laptop]
default_machine: laptop  # the follower's nodes, from the include
include: [../sim/followers/colour.yaml]
nodes:
  sim:
    plugin: sim_world
    machine: robot
    params: {world: graphs/sim/worlds/corridor.yaml, width: 640, height: 480, fps: 15, seed: 1,
             camera_height: 1.4, max_speed: 1.6,
             auto_exposure_s: 0.5, exposure_compensation: 1.0}
  score:
    plugin: sim_score
    machine: robot
    params: {follower: colour, distance: 1.5, world: graphs/sim/worlds/corridor.yaml,
             plot: output/distributed/corridor_colour.png}
  video:
    plugin: overlay_video_writer
    machine: robot
    params: {path: output/distributed/corridor_colour.avi, fps: 15}
