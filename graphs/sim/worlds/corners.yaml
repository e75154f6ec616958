# Two 90-degree corners: a 2 m corridor east, a left turn north, a right turn east again. The
# target walks 55 m and cuts each corner close to its inner side, so that a robot 1.5 m behind
# loses sight of them behind the inner corner (left turn: the corner at (18, 1); right turn:
# the one at (20, 13)) until it comes round itself. The robot starts 1.5 m behind them.
name: corners
ceiling: 2.6
textures: {seed: 11, wall_rgb: [185, 192, 198], floor_rgb: [100, 100, 108], clutter: 0.5}
walls:
  # Right-hand wall and left-hand wall of the walk, then the two end walls.
  - points: [[-3, -1], [20, -1], [20, 13], [42, 13]]
  - points: [[-3, 1], [18, 1], [18, 15], [42, 15]]
  - points: [[-3, -1], [-3, 1]]
  - points: [[42, 13], [42, 15]]
target:
  name: target
  shirt_rgb: [30, 90, 200]
  trousers_rgb: [60, 50, 40]
  start: {x: 1.5, y: 0.4, heading_deg: 0}
  start_time: 2
  accel: 0.8
  path:
    - {x: 18.5, y: 0.4, speed: 1.1}
    - {x: 19.3, y: 12.5, speed: 1.0}
    - {x: 20.5, y: 13.5, speed: 1.0}
    - {x: 40, y: 13.5, speed: 1.1}
robot: {x: 0, y: 0.4, heading_deg: 0}
