# A short occlusion: at about t = 12 s someone crosses between the robot and the target
# from a side corridor (in other clothes), and the target later walks past a pillar.
name: occlusion
ceiling: 2.6
textures: {seed: 21, wall_rgb: [192, 186, 176], floor_rgb: [108, 100, 92], clutter: 0.5}
walls:
  # Main corridor (y -1.5 to 1.5) crossed by a side corridor at x 10 to 11.4.
  - points: [[-3, 1.5], [10, 1.5], [10, 7]]
  - points: [[11.4, 7], [11.4, 1.5], [52, 1.5]]
  - points: [[-3, -1.5], [10, -1.5], [10, -7]]
  - points: [[11.4, -7], [11.4, -1.5], [52, -1.5]]
  - points: [[-3, -1.5], [-3, 1.5]]
  - points: [[52, -1.5], [52, 1.5]]
  - points: [[10, 7], [11.4, 7]]
  - points: [[10, -7], [11.4, -7]]
occluders:
  - {shape: cylinder, x: 26, y: 0.7, diameter: 0.5, height: 2.6, rgb: [150, 150, 160]}
target:
  name: target
  shirt_rgb: [210, 120, 20]
  trousers_rgb: [40, 40, 50]
  start: {x: 1.5, y: 0, heading_deg: 0}
  start_time: 2
  accel: 0.8
  path:
    - {x: 22, y: 0, speed: 1.0}
    - {x: 30, y: -0.3, speed: 1.0}
    - {x: 48, y: 0, speed: 1.1}
people:
  - name: crossing
    shirt_rgb: [60, 60, 65]
    trousers_rgb: [90, 80, 60]
    start: {x: 10.7, y: 6, heading_deg: -90}
    start_time: 7
    accel: 0.8
    path:
      - {x: 10.7, y: -6, speed: 1.2}
robot: {x: 0, y: 0, heading_deg: 0}
