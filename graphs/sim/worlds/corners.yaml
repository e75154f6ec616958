# Two 90-degree corners: a corridor east, a left turn north, a right turn east again. The
# target walks 55 m round both corners, out of the robot's view behind each inner corner
# until the robot follows them round it. The robot starts 1.5 m behind them.
name: corners
ceiling: 2.6
textures: {seed: 11, wall_rgb: [185, 192, 198], floor_rgb: [100, 100, 108], clutter: 0.5}
walls:
  # Outer (right-hand) wall and inner (left-hand) wall of the walk, then the two end walls.
  - points: [[-3, -1.2], [20, -1.2], [20, 12.6], [42, 12.6]]
  - points: [[-3, 1.2], [17.6, 1.2], [17.6, 15], [42, 15]]
  - points: [[-3, -1.2], [-3, 1.2]]
  - points: [[42, 12.6], [42, 15]]
target:
  name: target
  shirt_rgb: [30, 90, 200]
  trousers_rgb: [60, 50, 40]
  start: {x: 1.5, y: 0, heading_deg: 0}
  start_time: 2
  accel: 0.8
  path:
    - {x: 18.8, y: 0, speed: 1.1}
    - {x: 18.8, y: 13.8, speed: 1.0}
    - {x: 39, y: 13.8, speed: 1.1}
robot: {x: 0, y: 0, heading_deg: 0}
