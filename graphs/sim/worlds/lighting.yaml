# Interior light to daylight: a 55 m corridor under warm lamps that opens into a glazed hall;
# the light turns from 3200 K at 0.75 to daylight (6500 K, 1.5) as the target walks in, and
# back to the lamps at the far end.
name: lighting
ceiling: 2.8
textures: {seed: 5, wall_rgb: [200, 196, 186], floor_rgb: [118, 108, 96], clutter: 0.5}
walls:
  - points: [[-3, 1.2], [20, 1.2], [20, 4], [34, 4], [34, 1.2], [58, 1.2]]
  - points: [[-3, -1.2], [20, -1.2], [20, -4], [34, -4], [34, -1.2], [58, -1.2]]
  - points: [[-3, -1.2], [-3, 1.2]]
  - points: [[58, -1.2], [58, 1.2]]
lighting:
  - {t: 0, brightness: 0.75, colour_temp_k: 3200}
  - {t: 16, brightness: 0.75, colour_temp_k: 3200}
  - {t: 22, brightness: 1.5, colour_temp_k: 6500}
  - {t: 34, brightness: 1.5, colour_temp_k: 6500}
  - {t: 40, brightness: 0.8, colour_temp_k: 3500}
target:
  name: target
  shirt_rgb: [40, 150, 60]
  trousers_rgb: [50, 50, 55]
  start: {x: 1.5, y: 0, heading_deg: 0}
  start_time: 2
  accel: 0.8
  path:
    - {x: 26, y: 0.5, speed: 1.1}
    - {stop: 2}
    - {x: 54, y: 0, speed: 1.1}
robot: {x: 0, y: 0, heading_deg: 0}
