// World file reader: every value checked, every error as FILE:LINE:COL: key 'K': what.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "world.hpp"

namespace tether::sim {
namespace {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& what) const {
    std::ostringstream o;
    o << file_;
    if (n.Mark().line >= 0) o << ":" << n.Mark().line + 1 << ":" << n.Mark().column + 1;
    o << ": key '" << key << "': " << what;
    throw std::runtime_error(o.str());
  }

  void only_keys(const YAML::Node& map, const std::string& where,
                 const std::set<std::string>& keys) const {
    if (!map.IsMap()) fail(map, where, "expected a map");
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      if (!keys.count(k)) {
        std::string list;
        for (const auto& s : keys) list += (list.empty() ? "" : ", ") + s;
        fail(kv.first, where.empty() ? k : where + "." + k, "unknown key (known: " + list + ")");
      }
    }
  }

  double number(const YAML::Node& n, const std::string& key, double lo = -1e9,
                double hi = 1e9) const {
    if (!n.IsScalar()) fail(n, key, "expected a number");
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, key, "'" + n.Scalar() + "' is not a number");
    }
    if (!std::isfinite(v)) fail(n, key, "must be finite");
    if (v < lo || v > hi) {
      std::ostringstream o;
      o << v << " is out of range [" << lo << ", " << hi << "]";
      fail(n, key, o.str());
    }
    return v;
  }

  double number_or(const YAML::Node& map, const std::string& k, const std::string& where,
                   double dflt, double lo = -1e9, double hi = 1e9) const {
    const YAML::Node n = map[k];
    return n ? number(n, where + k, lo, hi) : dflt;
  }

  std::string text(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a name (text), not a list or map");
    return n.Scalar();
  }

  bool boolean(const YAML::Node& n, const std::string& key) const {
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, key, "expected true or false");
    }
  }

  Rgb rgb(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 3) fail(n, key, "expected [r, g, b], each 0-255");
    return {number(n[0], key, 0, 255), number(n[1], key, 0, 255), number(n[2], key, 0, 255)};
  }

  std::array<double, 2> point(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 2) fail(n, key, "expected a point [x, y] in metres");
    return {number(n[0], key), number(n[1], key)};
  }

  Wall wall(const YAML::Node& n, const std::string& key) const {
    Wall w;
    YAML::Node pts = n;
    if (n.IsMap()) {
      only_keys(n, key, {"points", "closed"});
      pts = n["points"];
      if (!pts) fail(n, key + ".points", "missing: a wall needs its points [[x, y], ...]");
      if (n["closed"]) w.closed = boolean(n["closed"], key + ".closed");
    }
    if (!pts.IsSequence() || pts.size() < 2)
      fail(pts, key, "a wall is a list of at least 2 points [[x, y], [x, y], ...]");
    for (size_t i = 0; i < pts.size(); ++i) {
      w.points.push_back(point(pts[i], key + "[" + std::to_string(i) + "]"));
      if (i > 0 && w.points[i] == w.points[i - 1])
        fail(pts[i], key + "[" + std::to_string(i) + "]", "repeats the point before it");
    }
    return w;
  }

  Occluder occluder(const YAML::Node& n, const std::string& key) const {
    only_keys(n, key, {"shape", "x", "y", "width", "depth", "diameter", "height", "yaw_deg", "rgb"});
    Occluder o;
    if (n["shape"]) {
      const std::string s = text(n["shape"], key + ".shape");
      if (s == "box") o.shape = Occluder::Shape::Box;
      else if (s == "cylinder") o.shape = Occluder::Shape::Cylinder;
      else fail(n["shape"], key + ".shape", "'" + s + "' is not box or cylinder");
    }
    if (!n["x"] || !n["y"]) fail(n, key, "an occluder needs its centre x and y");
    o.x = number(n["x"], key + ".x");
    o.y = number(n["y"], key + ".y");
    o.width = number_or(n, "width", key + ".", 0.5, 0.01, 100);
    o.depth = number_or(n, "depth", key + ".", o.width, 0.01, 100);
    if (n["diameter"]) o.width = o.depth = number(n["diameter"], key + ".diameter", 0.01, 100);
    o.height = number_or(n, "height", key + ".", 2.0, 0.01, 100);
    o.yaw = number_or(n, "yaw_deg", key + ".", 0) * M_PI / 180;
    if (n["rgb"]) o.rgb = rgb(n["rgb"], key + ".rgb");
    return o;
  }

  Person person(const YAML::Node& n, const std::string& key, bool target) const {
    only_keys(n, key, {"name", "shirt_rgb", "trousers_rgb", "hair_rgb", "hair_back", "height",
                       "start", "start_time", "accel", "path"});
    Person p;
    p.name = n["name"] ? text(n["name"], key + ".name") : key;
    if (n["shirt_rgb"]) p.shirt = rgb(n["shirt_rgb"], key + ".shirt_rgb");
    if (n["trousers_rgb"]) p.trousers = rgb(n["trousers_rgb"], key + ".trousers_rgb");
    if (n["hair_rgb"]) p.hair = rgb(n["hair_rgb"], key + ".hair_rgb");
    if (n["hair_back"]) p.hair_back = boolean(n["hair_back"], key + ".hair_back");
    p.height = number_or(n, "height", key + ".", 1.75, 1.0, 2.2);
    p.start_time = number_or(n, "start_time", key + ".", 0, 0, 1e6);
    p.accel = number_or(n, "accel", key + ".", 0, 0, 20);
    const YAML::Node s = n["start"];
    if (!s) fail(n, key + ".start", "missing: where the person stands first, {x, y, heading_deg}");
    only_keys(s, key + ".start", {"x", "y", "heading_deg"});
    if (!s["x"] || !s["y"]) fail(s, key + ".start", "needs x and y");
    p.start_x = number(s["x"], key + ".start.x");
    p.start_y = number(s["y"], key + ".start.y");
    p.start_heading = number_or(s, "heading_deg", key + ".start.", 0) * M_PI / 180;
    const YAML::Node path = n["path"];
    if (path) {
      if (!path.IsSequence()) fail(path, key + ".path", "expected a list of steps");
      for (size_t i = 0; i < path.size(); ++i) {
        const std::string k = key + ".path[" + std::to_string(i) + "]";
        const YAML::Node st = path[i];
        only_keys(st, k, {"x", "y", "speed", "stop", "turn_deg"});
        PathStep step;
        if (st["stop"]) {
          if (st["x"] || st["y"] || st["speed"])
            fail(st, k, "a step either walks (x, y, speed) or stops (stop, turn_deg), not both");
          step.stop = true;
          step.stop_s = number(st["stop"], k + ".stop", 0, 1e5);
          step.turn = number_or(st, "turn_deg", k + ".", 0, -3600, 3600) * M_PI / 180;
        } else {
          if (!st["x"] || !st["y"]) fail(st, k, "a walking step needs x and y (or stop: SECONDS)");
          if (st["turn_deg"]) fail(st["turn_deg"], k + ".turn_deg", "only a stop turns on the spot");
          step.x = number(st["x"], k + ".x");
          step.y = number(st["y"], k + ".y");
          step.speed = number_or(st, "speed", k + ".", 1.0, 0.05, target ? 1.2 : 3.0);
        }
        p.path.push_back(step);
      }
    }
    return p;
  }

 private:
  std::string file_;
};

}  // namespace

World parse_world(const std::string& yaml, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file + ":" + std::to_string(e.mark.line + 1) + ":" +
                             std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  // Wrong node types (a list where a name is expected, ...) are YAML errors at the node.
  try {
    Reader r(file);
    if (!root.IsMap()) r.fail(root, "", "a world file is a map (walls, target, robot, ...)");
    r.only_keys(root, "", {"name", "ceiling", "walls", "occluders", "target", "people", "lighting",
                           "textures", "robot"});
    World w;
    w.file = file;
    w.name = root["name"] ? r.text(root["name"], "name")
                          : std::filesystem::path(file).stem().string();
    w.ceiling = r.number_or(root, "ceiling", "", 2.6, 2.0, 20);
    const YAML::Node walls = root["walls"];
    if (!walls || !walls.IsSequence() || walls.size() == 0)
      r.fail(walls ? walls : root, "walls", "a world needs a list of walls (polylines [[x, y], ...])");
    for (size_t i = 0; i < walls.size(); ++i)
      w.walls.push_back(r.wall(walls[i], "walls[" + std::to_string(i) + "]"));
    if (const YAML::Node occ = root["occluders"]) {
      if (!occ.IsSequence()) r.fail(occ, "occluders", "expected a list");
      for (size_t i = 0; i < occ.size(); ++i)
        w.occluders.push_back(r.occluder(occ[i], "occluders[" + std::to_string(i) + "]"));
    }
    if (!root["target"]) r.fail(root, "target", "missing: the person to follow");
    w.target = r.person(root["target"], "target", true);
    if (const YAML::Node ppl = root["people"]) {
      if (!ppl.IsSequence()) r.fail(ppl, "people", "expected a list");
      for (size_t i = 0; i < ppl.size(); ++i)
        w.others.push_back(r.person(ppl[i], "people[" + std::to_string(i) + "]", false));
    }
    if (const YAML::Node l = root["lighting"]) {
      if (!l.IsSequence()) r.fail(l, "lighting", "expected a list of {t, brightness, colour_temp_k}");
      for (size_t i = 0; i < l.size(); ++i) {
        const std::string k = "lighting[" + std::to_string(i) + "]";
        r.only_keys(l[i], k, {"t", "brightness", "colour_temp_k"});
        LightKey key;
        if (!l[i]["t"]) r.fail(l[i], k + ".t", "missing: the time of this light, s");
        key.t = r.number(l[i]["t"], k + ".t", 0, 1e6);
        key.brightness = r.number_or(l[i], "brightness", k + ".", 1.0, 0.05, 5);
        key.colour_temp_k = r.number_or(l[i], "colour_temp_k", k + ".", 4500, 1500, 12000);
        if (!w.lighting.empty() && key.t <= w.lighting.back().t)
          r.fail(l[i]["t"], k + ".t", "times must increase");
        w.lighting.push_back(key);
      }
    }
    if (const YAML::Node t = root["textures"]) {
      r.only_keys(t, "textures", {"seed", "wall_rgb", "floor_rgb", "ceiling_rgb", "clutter"});
      w.textures.seed = static_cast<int>(r.number_or(t, "seed", "textures.", 1, 0, 2e9));
      if (t["wall_rgb"]) w.textures.wall = r.rgb(t["wall_rgb"], "textures.wall_rgb");
      if (t["floor_rgb"]) w.textures.floor = r.rgb(t["floor_rgb"], "textures.floor_rgb");
      if (t["ceiling_rgb"]) w.textures.ceiling = r.rgb(t["ceiling_rgb"], "textures.ceiling_rgb");
      w.textures.clutter = r.number_or(t, "clutter", "textures.", 0.5, 0, 4);
    }
    if (const YAML::Node rb = root["robot"]) {
      r.only_keys(rb, "robot", {"x", "y", "heading_deg"});
      w.robot_x = r.number_or(rb, "x", "robot.", 0);
      w.robot_y = r.number_or(rb, "y", "robot.", 0);
      w.robot_theta = r.number_or(rb, "heading_deg", "robot.", 0) * M_PI / 180;
    }
    return w;
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file + ":" + std::to_string(e.mark.line + 1) + ":" +
                             std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
}

World load_world(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot read world file '" + path +
                             "' (relative paths are from the working directory; graphs/sim/worlds/ "
                             "has corridor.yaml, corners.yaml, ...)");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_world(ss.str(), path);
}

LightKey light_at(const World& w, double t) {
  if (w.lighting.empty()) return LightKey{};
  if (t <= w.lighting.front().t) return w.lighting.front();
  if (t >= w.lighting.back().t) return w.lighting.back();
  auto hi = std::upper_bound(w.lighting.begin(), w.lighting.end(), t,
                             [](double v, const LightKey& k) { return v < k.t; });
  auto lo = hi - 1;
  const double a = (t - lo->t) / (hi->t - lo->t);
  return {t, lo->brightness + a * (hi->brightness - lo->brightness),
          lo->colour_temp_k + a * (hi->colour_temp_k - lo->colour_temp_k)};
}

}  // namespace tether::sim
