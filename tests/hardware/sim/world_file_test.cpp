// World files: the shipped worlds load, scripts walk as written, and every mistake is named
// with its file, line and key.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <stdexcept>

#include "person_motion.hpp"
#include "simulation.hpp"
#include "world.hpp"

using namespace tether::sim;

namespace {

const char* kMinimal = R"(walls:
  - [[0, -1], [10, -1]]
target:
  start: {x: 1, y: 0}
  path:
    - {x: 5, y: 0, speed: 1.0}
    - {stop: 2, turn_deg: 90}
    - {x: 5, y: 3, speed: 0.5}
)";

std::string error_of(const std::string& yaml) {
  try {
    parse_world(yaml, "w.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SimWorldFile, ScriptWalksStopsAndTurns) {
  const World w = parse_world(kMinimal, "w.yaml");
  EXPECT_EQ(w.name, "w");
  PersonMotion m(w.target);
  EXPECT_DOUBLE_EQ(m.end_time(), 4 + 2 + 6);
  PersonPose p = m.at(2);
  EXPECT_DOUBLE_EQ(p.x, 3);
  EXPECT_DOUBLE_EQ(p.speed, 1.0);
  EXPECT_DOUBLE_EQ(p.heading, 0);
  p = m.at(5);  // standing, half turned
  EXPECT_DOUBLE_EQ(p.x, 5);
  EXPECT_DOUBLE_EQ(p.speed, 0);
  EXPECT_NEAR(p.heading, M_PI / 4, 1e-12);
  p = m.at(9);
  EXPECT_NEAR(p.y, 1.5, 1e-12);
  EXPECT_NEAR(p.heading, M_PI / 2, 1e-12);
  EXPECT_NEAR(p.walked, 5.5, 1e-12);
  EXPECT_FALSE(p.done);
  p = m.at(20);
  EXPECT_TRUE(p.done);
  EXPECT_NEAR(p.y, 3, 1e-12);
}

TEST(SimWorldFile, ShippedWorldsLoad) {
  const std::filesystem::path dir = std::filesystem::path(TETHER_SOURCE_DIR) / "graphs/sim/worlds";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    const World w = load_world(e.path().string());
    PersonMotion m(w.target);
    EXPECT_GT(m.end_time(), 10);
    // The robot starts about 1.5 m behind the target, facing them.
    const double dx = w.target.start_x - w.robot_x, dy = w.target.start_y - w.robot_y;
    EXPECT_NEAR(std::hypot(dx, dy), 1.5, 0.3);
    EXPECT_NEAR(std::remainder(std::atan2(dy, dx) - w.robot_theta, 2 * M_PI), 0, 0.1);
    ++n;
  }
  EXPECT_GE(n, 1);
}

TEST(SimWorldFile, CorridorIsASixtyMetreWalkWithStops) {
  const World w = load_world(std::string(TETHER_SOURCE_DIR) + "/graphs/sim/worlds/corridor.yaml");
  PersonMotion m(w.target);
  EXPECT_GE(m.at(1e6).walked, 60);
  int stops = 0;
  for (const PathStep& s : w.target.path) {
    stops += s.stop;
    if (!s.stop) {
      EXPECT_LE(s.speed, 1.2);
      EXPECT_GE(s.speed, 1.0);
    }
  }
  EXPECT_GE(stops, 1);
}

TEST(SimWorldFile, ErrorsNameFileLineAndKey) {
  EXPECT_EQ(error_of("walls: [[[0, 0], [1, 0]]]\n"),
            "w.yaml:1:1: key 'target': missing: the person to follow");
  EXPECT_EQ(error_of("walls: [[[0, 0], [1, 0]]]\ntarget: {start: {x: 1, y: 0}}\nwals: []\n"),
            "w.yaml:3:1: key 'wals': unknown key (known: ceiling, lighting, name, occluders, "
            "people, robot, target, textures, walls)");
  EXPECT_EQ(error_of("walls: [[[0, 0], [1, zero]]]\ntarget: {start: {x: 1, y: 0}}\n"),
            "w.yaml:1:22: key 'walls[0][1]': 'zero' is not a number");
  EXPECT_EQ(error_of("walls: [[[0, 0]]]\ntarget: {start: {x: 1, y: 0}}\n"),
            "w.yaml:1:9: key 'walls[0]': a wall is a list of at least 2 points [[x, y], [x, y], ...]");
  EXPECT_EQ(error_of("walls: [[[0, 0], [1, 0]]]\ntarget:\n  start: {x: 1, y: 0}\n  path:\n"
                     "    - {x: 5, y: 0, speed: 2.0}\n"),
            "w.yaml:5:27: key 'target.path[0].speed': 2 is out of range [0.05, 1.2]");
  EXPECT_EQ(error_of("walls: [[[0, 0], [1, 0]]]\ntarget:\n  start: {x: 1, y: 0}\n  path:\n"
                     "    - {stop: 2, x: 3}\n"),
            "w.yaml:5:7: key 'target.path[0]': a step either walks (x, y, speed) or stops "
            "(stop, turn_deg), not both");
  EXPECT_EQ(error_of("walls: [[[0, 0], [1, 0]]]\ntarget: {start: {x: 1, y: 0}}\n"
                     "lighting:\n  - {t: 5}\n  - {t: 2}\n"),
            "w.yaml:5:9: key 'lighting[1].t': times must increase");
  EXPECT_EQ(error_of("walls: [[[0, 0], [1, 0]]]\ntarget: {start: {x: 1, y: 0}, shirt_rgb: [1, 2]}\n"),
            "w.yaml:2:42: key 'target.shirt_rgb': expected [r, g, b], each 0-255");
  EXPECT_EQ(error_of("walls: [[[0, 0], [1, 0]]\n"), "w.yaml:2:1: end of sequence flow not found");
  EXPECT_EQ(error_of("name: [a, b]\nwalls: [[[0, 0], [1, 0]]]\ntarget: {start: {x: 1, y: 0}}\n"),
            "w.yaml:1:7: key 'name': expected a name (text), not a list or map");
  EXPECT_EQ(error_of("walls: [[[0, 0], [1, 0]]]\ntarget: {start: {x: 1, y: 0}}\n"
                     "occluders: [{x: 1, y: 1, shape: [box]}]\n"),
            "w.yaml:3:33: key 'occluders[0].shape': expected a name (text), not a list or map");
  EXPECT_EQ(error_of("walls: [[[0, 0], [1, 0]]]\ntarget: {start: {x: 1, y: 0}, hair_back: [1]}\n"),
            "w.yaml:2:42: key 'target.hair_back': expected true or false");
  EXPECT_EQ(error_of("occluders: []\n"),
            "w.yaml:1:1: key 'walls': a world needs a list of walls (polylines [[x, y], ...])");
  try {
    load_world("no/such/world.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot read world file 'no/such/world.yaml'"),
              std::string::npos);
  }
}

TEST(SimWorldFile, AccelRampsTheSpeedUpFromAndDownToEachStop) {
  World w = parse_world(
      "walls: [[[0, -2], [20, -2]]]\n"
      "target:\n  start: {x: 0, y: 0}\n  accel: 0.5\n"
      "  path: [{x: 10, y: 0, speed: 1.0}, {stop: 1}]\n",
      "w.yaml");
  PersonMotion m(w.target);
  // 2 s up to 1 m/s (1 m), 8 m cruising (8 s), 2 s down (1 m), then the 1 s stop.
  EXPECT_NEAR(m.end_time(), 2 + 8 + 2 + 1, 1e-9);
  EXPECT_NEAR(m.at(1).speed, 0.5, 1e-9);
  EXPECT_NEAR(m.at(1).x, 0.25, 1e-9);
  EXPECT_NEAR(m.at(2).x, 1.0, 1e-9);
  EXPECT_NEAR(m.at(6).speed, 1.0, 1e-9);
  EXPECT_NEAR(m.at(6).x, 5.0, 1e-9);
  EXPECT_NEAR(m.at(11).speed, 0.5, 1e-9);
  EXPECT_NEAR(m.at(11).x, 10 - 0.25, 1e-9);
  EXPECT_NEAR(m.at(12.5).x, 10, 1e-9);
  EXPECT_NEAR(m.at(12.5).speed, 0, 1e-9);
}

TEST(SimWorldFile, DamagedFilesAreErrorsNeverCrashes) {
  // Seeded byte damage to a shipped world: each version loads (and renders) or is refused
  // with a message naming the file; none crashes, hangs or throws anything else.
  std::ifstream in(std::string(TETHER_SOURCE_DIR) + "/graphs/sim/worlds/occlusion.yaml");
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::mt19937 rng(5);
  const std::string alphabet = "[]{}:,-. 0123456789ex\n#'\"a";
  int refused = 0, loaded = 0;
  for (int i = 0; i < 1500; ++i) {
    std::string text = good;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const size_t at = rng() % text.size();
      switch (rng() % 3) {
        case 0: text[at] = alphabet[rng() % alphabet.size()]; break;
        case 1: text.erase(at, 1 + rng() % 8); break;
        default: text.insert(at, 1, alphabet[rng() % alphabet.size()]);
      }
    }
    try {
      const World w = parse_world(text, "w.yaml");
      PersonMotion m(w.target);
      (void)m.at(5.0);
      if (++loaded % 25 == 0) {  // and some of them rendered
        SimConfig c;
        c.width = 16, c.height = 12;
        Simulation sim(w, c);
        sim.step();
        EXPECT_EQ(sim.frame().image.cols, 16);
      }
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("w.yaml", 0), 0u) << e.what();
      ++refused;
    }
  }
  EXPECT_GT(refused, 100);
  EXPECT_GT(loaded, 100);
}
