// The simulated world as a world file describes it (graphs/sim/worlds/*.yaml, docs/sim.md):
// walls, occluders, people with scripted walks, lighting over time, the robot's start pose.
// World frame: x, y on the floor (m), z up; headings in rad, counter-clockwise from +x.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace tether::sim {

using Rgb = std::array<double, 3>;  ///< 0-255 per channel, red first

/// Wall polyline from the floor to the ceiling.
struct Wall {
  std::vector<std::array<double, 2>> points;  ///< at least 2
  bool closed = false;                        ///< last point joins the first
};

/// A box or a vertical cylinder standing on the floor (pillars, cabinets).
struct Occluder {
  enum class Shape { Box, Cylinder } shape = Shape::Box;
  double x = 0, y = 0;            ///< centre of the footprint
  double width = 0.5, depth = 0.5;  ///< box: along its yaw and across; cylinder: diameters
  double height = 2.0;
  double yaw = 0;
  Rgb rgb{150, 150, 150};
};

/// One leg of a scripted walk: walk to (x, y) at `speed`, or stand still for `stop_s`.
struct PathStep {
  bool stop = false;
  double x = 0, y = 0, speed = 1.0;  ///< walk: target point, m/s (<= 1.2 for the target)
  double stop_s = 0;                 ///< stop: seconds standing still
  double turn = 0;                   ///< stop: turn on the spot by this much (rad) meanwhile
};

struct Person {
  std::string name;
  Rgb shirt{200, 30, 30}, trousers{40, 40, 60}, hair{40, 30, 25};
  double height = 1.75;           ///< m
  double start_x = 0, start_y = 0, start_heading = 0;
  double start_time = 0;          ///< s: stands at the start until then
  double accel = 0;               ///< m/s^2 when starting, stopping, changing speed (0: at once)
  std::vector<PathStep> path;
  bool hair_back = false;         ///< hair covers the back of the head (else only its top)
};

/// Light at a time of the run; between keys it changes linearly.
struct LightKey {
  double t = 0;                  ///< s
  double brightness = 1.0;       ///< multiplies every surface's colour
  double colour_temp_k = 4500;   ///< 3200: warm interior light, 6500: daylight
};

struct Textures {
  int seed = 1;
  Rgb wall{190, 185, 170}, floor{120, 110, 100}, ceiling{215, 215, 210};
  double clutter = 0.5;  ///< doors and posters per metre of wall, relative (0: bare walls)
};

struct World {
  std::string file;      ///< where it was read from
  std::string name;      ///< file name without folder and extension
  double ceiling = 2.6;  ///< ceiling height, m
  std::vector<Wall> walls;
  std::vector<Occluder> occluders;
  Person target;
  std::vector<Person> others;
  std::vector<LightKey> lighting;  ///< sorted by t; empty: constant default light
  Textures textures;
  double robot_x = 0, robot_y = 0, robot_theta = 0;
};

/// Reads a world file. Errors (std::runtime_error) read `FILE:LINE:COL: key 'K': what`.
World load_world(const std::string& path);
/// Same, from YAML text; `file` names it in errors.
World parse_world(const std::string& yaml, const std::string& file);

/// Light at time t (s): interpolated between the keys.
LightKey light_at(const World& w, double t);

}  // namespace tether::sim
