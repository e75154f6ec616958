# A 75 m office corridor, 2.4 m wide, with a wider hall half way. The target walks 62 m
# away from the robot at 1.0-1.2 m/s and stops twice. The robot starts 1.5 m behind them.
name: corridor
ceiling: 2.6
textures: {seed: 3, wall_rgb: [196, 190, 172], floor_rgb: [112, 104, 96], clutter: 0.6}
walls:
  - points: [[-3, 1.2], [30, 1.2], [30, 2.4], [36, 2.4], [36, 1.2], [72, 1.2]]
  - points: [[-3, -1.2], [30, -1.2], [30, -2.4], [36, -2.4], [36, -1.2], [72, -1.2]]
  - points: [[-3, -1.2], [-3, 1.2]]
  - points: [[72, -1.2], [72, 1.2]]
occluders:
  - {shape: box, x: 33, y: 2.1, width: 1.2, depth: 0.5, height: 0.9, rgb: [120, 80, 50]}
target:
  name: target
  shirt_rgb: [200, 30, 35]
  trousers_rgb: [40, 45, 70]
  start: {x: 1.5, y: 0, heading_deg: 0}
  start_time: 2
  accel: 0.8
  path:
    - {x: 20, y: 0, speed: 1.1}
    - {stop: 3}
    - {x: 33, y: 0.3, speed: 1.0}
    - {x: 45, y: -0.2, speed: 1.2}
    - {stop: 2}
    - {x: 63.5, y: 0, speed: 1.1}
robot: {x: 0, y: 0, heading_deg: 0}
