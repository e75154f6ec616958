# A second person in the same clothes: they come the other way along a 3.6 m wide corridor,
# pass beside the target at about t = 14 s, then turn and walk the same way near them for a
# while before leaving by a side door.
name: distractor
ceiling: 2.7
textures: {seed: 8, wall_rgb: [190, 188, 180], floor_rgb: [110, 104, 98], clutter: 0.5}
walls:
  - points: [[-3, 1.8], [36, 1.8], [36, 5], [38, 5], [38, 1.8], [56, 1.8]]
  - points: [[-3, -1.8], [56, -1.8]]
  - points: [[-3, -1.8], [-3, 1.8]]
  - points: [[56, -1.8], [56, 1.8]]
target:
  name: target
  shirt_rgb: [200, 30, 35]
  trousers_rgb: [40, 45, 70]
  start: {x: 1.5, y: 0, heading_deg: 0}
  start_time: 2
  accel: 0.8
  path:
    - {x: 50, y: 0, speed: 1.0}
people:
  - name: same clothes
    shirt_rgb: [200, 30, 35]
    trousers_rgb: [40, 45, 70]
    start: {x: 30, y: -1.0, heading_deg: 180}
    start_time: 0
    accel: 0.8
    path:
      - {x: 14, y: -1.0, speed: 1.0}
      - {stop: 1.5, turn_deg: 180}
      - {x: 30, y: -0.9, speed: 1.05}
      - {x: 37, y: 1.0, speed: 1.0}
      - {x: 37, y: 4.5, speed: 1.0}
robot: {x: 0, y: 0, heading_deg: 0}
