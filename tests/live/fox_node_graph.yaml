# foxglove_server in a graph that chooses its streams (tests/live): generated frames paced at
# 15 fps and their ground truth, served as /camera and /truth on any free port.
nodes:
  frames:
    plugin: synthetic_person
    params: {width: 320, height: 240, frames: 4500, fps: 15, realtime: true}
  fox:
    plugin: foxglove_server
    params: {topics: "/camera,/truth", port: 0}
edges:
  - {from: frames.image, to: fox.in0, policy: drop-oldest, depth: 2}
  - {from: frames.truth, to: fox.in1, policy: drop-oldest, depth: 2}
